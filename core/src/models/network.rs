//! An ONNX model in tract, checked against its card and optimised once: named image input at the card's
//! size, named outputs in the order asked for. Runs a filled input tensor and hands back the outputs.

use tract_onnx::prelude::*;
use tract_onnx::tract_hir::infer::Factoid;

use super::card::Input;
use super::output::OpTime;
use super::{ModelError, Timed};

/// A loaded, optimised model.
#[derive(Debug)]
pub struct Network {
    plan: Arc<TypedRunnableModel>,
    input_shape: [usize; 4],
    /// Shapes of the outputs, in the order asked for.
    output_shapes: Vec<Vec<usize>>,
}

fn names(model: &InferenceModel, outlets: &[OutletId], of_node: bool) -> Vec<String> {
    outlets
        .iter()
        .map(|&outlet| {
            let node = model.node(outlet.node).name.clone();
            match model.outlet_label(outlet) {
                Some(label) if !of_node => label.to_owned(),
                _ => node,
            }
        })
        .collect()
}

impl Network {
    /// Parses `onnx` and checks it has `input` (name, and shape where the file fixes one) and the named
    /// `outputs`; the plan then returns exactly those outputs in that order.
    pub fn load(onnx: &[u8], input: &Input, outputs: &[&str]) -> Result<Self, ModelError> {
        let mut model = tract_onnx::onnx()
            .model_for_read(&mut std::io::Cursor::new(onnx))
            .map_err(ModelError::onnx)?;
        let input_names = names(&model, model.input_outlets().map_err(ModelError::onnx)?, true);
        let Some(index) = input_names.iter().position(|n| *n == input.name) else {
            return Err(ModelError::NoSuchInput {
                name: input.name.clone(),
                found: input_names.join(", "),
            });
        };
        let shape = input.shape();
        let declared = &model.input_fact(index).map_err(ModelError::onnx)?.shape;
        let fixed: Vec<Option<usize>> = declared
            .dims()
            .map(|dim| {
                dim.concretize()
                    .and_then(|d| d.as_i64())
                    .and_then(|d| usize::try_from(d).ok())
            })
            .collect();
        let mismatch = fixed.len() != shape.len()
            || fixed
                .iter()
                .zip(shape)
                .any(|(d, s)| d.is_some_and(|d| d != s && d != 0));
        if mismatch && !declared.is_open() {
            let show = |d: &Option<usize>| d.map_or("?".to_owned(), |d| d.to_string());
            return Err(ModelError::InputShape {
                name: input.name.clone(),
                expected: format!("{shape:?}"),
                found: format!("[{}]", fixed.iter().map(show).collect::<Vec<_>>().join(", ")),
            });
        }
        model = model
            .with_input_fact(index, f32::fact(shape).into())
            .map_err(ModelError::onnx)?;
        let output_names = names(&model, model.output_outlets().map_err(ModelError::onnx)?, false);
        let mut chosen = Vec::with_capacity(outputs.len());
        for &wanted in outputs {
            let Some(position) = output_names.iter().position(|n| n == wanted) else {
                return Err(ModelError::NoSuchOutput {
                    name: wanted.to_owned(),
                    found: output_names.join(", "),
                });
            };
            chosen.push(model.output_outlets().map_err(ModelError::onnx)?[position]);
        }
        model.select_output_outlets(&chosen).map_err(ModelError::onnx)?;
        let typed = model.into_optimized().map_err(ModelError::onnx)?;
        let output_shapes = (0..outputs.len())
            .map(|i| {
                let fact = typed.output_fact(i).map_err(ModelError::onnx)?;
                fact.shape
                    .as_concrete()
                    .map(|dims| dims.to_vec())
                    .ok_or_else(|| ModelError::Onnx(format!("output {:?} has no fixed shape", outputs[i])))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let plan = typed.into_runnable().map_err(ModelError::onnx)?;
        Ok(Self {
            plan,
            input_shape: shape,
            output_shapes,
        })
    }

    /// Output shapes, in the order given to [`Network::load`].
    pub fn output_shapes(&self) -> &[Vec<usize>] {
        &self.output_shapes
    }

    /// Runs the model on `input` (the card's shape, filled by `fill_input`); one float vector per output.
    pub fn run(&self, input: &[f32]) -> Result<Vec<Vec<f32>>, ModelError> {
        let outputs = self
            .plan
            .run(tvec!(self.input_value(input)?))
            .map_err(ModelError::run)?;
        floats(&outputs)
    }

    /// [`Network::run`], timed on the clock `now_ms` (the caller's: this crate has none).
    pub fn run_timed(
        &self,
        input: &[f32],
        now_ms: impl Fn() -> f64,
    ) -> Result<Timed<Vec<Vec<f32>>>, ModelError> {
        let started = now_ms();
        let value = self.run(input)?;
        Ok(Timed {
            value,
            model_ms: now_ms() - started,
        })
    }

    fn input_value(&self, input: &[f32]) -> Result<TValue, ModelError> {
        Ok(Tensor::from_shape(&self.input_shape, input)
            .map_err(ModelError::run)?
            .into_tvalue())
    }

    /// Where a run's time goes: `runs` runs of `input` (after one warm-up), each node timed with `now_ms`
    /// (the caller's clock: this crate has none), summed per operator kind. Sorted, slowest first: (kind,
    /// nodes of that kind, ms per run).
    pub fn profile(
        &self,
        input: &[f32],
        runs: usize,
        now_ms: impl Fn() -> f64,
    ) -> Result<Vec<OpTime>, ModelError> {
        let mut state = self.plan.spawn().map_err(ModelError::run)?;
        state
            .run(tvec!(self.input_value(input)?))
            .map_err(ModelError::run)?;
        let mut by_kind: Vec<OpTime> = Vec::new();
        let mut node_kinds: Vec<Option<usize>> = Vec::new();
        for _ in 0..runs {
            state
                .run_plan_with_eval(
                    tvec!(self.input_value(input)?),
                    |context, op_state, node, inputs| {
                        let started = now_ms();
                        let outputs = tract_onnx::tract_core::plan::eval(context, op_state, node, inputs);
                        let ms = now_ms() - started;
                        if node_kinds.len() <= node.id {
                            node_kinds.resize(node.id + 1, None);
                        }
                        let kind = *node_kinds[node.id].get_or_insert_with(|| {
                            let name = node.op().name();
                            by_kind.iter().position(|k| k.kind == name).unwrap_or_else(|| {
                                by_kind.push(OpTime {
                                    kind: name.into_owned(),
                                    nodes: 0,
                                    ms_per_run: 0.0,
                                });
                                by_kind.len() - 1
                            })
                        });
                        by_kind[kind].ms_per_run += ms;
                        outputs
                    },
                )
                .map_err(ModelError::run)?;
        }
        for kind in node_kinds.into_iter().flatten() {
            by_kind[kind].nodes += 1;
        }
        for kind in &mut by_kind {
            kind.ms_per_run /= runs.max(1) as f64;
        }
        by_kind.sort_by(|a, b| b.ms_per_run.total_cmp(&a.ms_per_run));
        Ok(by_kind)
    }
}

fn floats(outputs: &[TValue]) -> Result<Vec<Vec<f32>>, ModelError> {
    outputs
        .iter()
        .map(|value| {
            let plain = value.try_as_plain_ram().map_err(ModelError::run)?;
            plain
                .as_slice::<f32>()
                .map(<[f32]>::to_vec)
                .map_err(ModelError::run)
        })
        .collect()
}
