//! An ONNX model in tract, checked against its card and optimised once: named image input at the card's
//! size, named outputs in the order asked for. Runs a filled input tensor and hands back the outputs.

use tract_onnx::prelude::*;
use tract_onnx::tract_hir::infer::Factoid;

use super::card::Input;
use super::output::{NodeTime, OpTime, Profile};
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
    pub(crate) fn load(onnx: &[u8], input: &Input, outputs: &[&str]) -> Result<Self, ModelError> {
        #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
        super::wasm_gemm::link();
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
        let mut typed = model
            .into_typed()
            .and_then(TypedModel::into_decluttered)
            .map_err(ModelError::onnx)?;
        if super::depthwise::ours() {
            super::depthwise::rewrite(&mut typed).map_err(ModelError::onnx)?;
        }
        if super::image_conv::ours() {
            super::image_conv::rewrite(&mut typed).map_err(ModelError::onnx)?;
        }
        #[cfg(any(
            target_arch = "x86_64",
            all(target_arch = "wasm32", target_feature = "simd128")
        ))]
        if super::pointwise::ours() {
            super::pointwise::rewrite(&mut typed).map_err(ModelError::onnx)?;
            if super::channels_last::ours() {
                super::channels_last::rewrite(&mut typed).map_err(ModelError::onnx)?;
            }
        }
        typed.optimize().map_err(ModelError::onnx)?;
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
    pub(crate) fn output_shapes(&self) -> &[Vec<usize>] {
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
    pub(crate) fn run_timed(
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
    /// (the caller's clock: this crate has none). Per operator kind (how many nodes of that kind, ms per
    /// run), and the `slowest` nodes on their own (name, kind, tract's description of the node), each
    /// slowest first.
    pub fn profile(
        &self,
        input: &[f32],
        runs: usize,
        slowest: usize,
        now_ms: impl Fn() -> f64,
    ) -> Result<Profile, ModelError> {
        let mut state = self.plan.spawn().map_err(ModelError::run)?;
        state
            .run(tvec!(self.input_value(input)?))
            .map_err(ModelError::run)?;
        let mut nodes: Vec<Option<NodeTime>> = Vec::new();
        for _ in 0..runs {
            state
                .run_plan_with_eval(
                    tvec!(self.input_value(input)?),
                    |context, op_state, node, inputs| {
                        let started = now_ms();
                        let outputs = tract_onnx::tract_core::plan::eval(context, op_state, node, inputs);
                        let ms = now_ms() - started;
                        if nodes.len() <= node.id {
                            nodes.resize(node.id + 1, None);
                        }
                        nodes[node.id]
                            .get_or_insert_with(|| NodeTime {
                                name: node.name.clone(),
                                kind: node.op().name().into_owned(),
                                detail: node.op().info().unwrap_or_default().join("; "),
                                ms_per_run: 0.0,
                            })
                            .ms_per_run += ms;
                        outputs
                    },
                )
                .map_err(ModelError::run)?;
        }
        let mut nodes: Vec<NodeTime> = nodes.into_iter().flatten().collect();
        for node in &mut nodes {
            node.ms_per_run /= runs.max(1) as f64;
        }
        let mut kinds: Vec<OpTime> = Vec::new();
        for node in &nodes {
            match kinds.iter_mut().find(|k| k.kind == node.kind) {
                Some(kind) => {
                    kind.nodes += 1;
                    kind.ms_per_run += node.ms_per_run;
                }
                None => kinds.push(OpTime {
                    kind: node.kind.clone(),
                    nodes: 1,
                    ms_per_run: node.ms_per_run,
                }),
            }
        }
        kinds.sort_by(|a, b| b.ms_per_run.total_cmp(&a.ms_per_run));
        nodes.sort_by(|a, b| b.ms_per_run.total_cmp(&a.ms_per_run));
        nodes.truncate(slowest);
        Ok(Profile {
            kinds,
            slowest: nodes,
        })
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
