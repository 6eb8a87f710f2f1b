//! The one tract operator each of our kernels runs as in a plan (`CobotsenseDepthwise`,
//! `CobotsensePointwise`, `CobotsenseImageConv`): one f32 input, the kernel (its weights, bias and clip)
//! held by the op, the output shape fixed when the op is made, the output written unzeroed into tract's
//! own tensor. What differs from kernel to kernel is its [`PlanKernel`].

use std::fmt::Debug;
use std::mem::MaybeUninit;
use std::sync::Arc;

use tract_onnx::prelude::*;
use tract_onnx::tract_core::internal::*;

/// A kernel of ours as a plan runs it.
pub(crate) trait PlanKernel: Debug + Clone + PartialEq + Send + Sync + 'static {
    /// Name of the operator in a plan's profile (`cargo bench --bench models`).
    const OP_NAME: &'static str;
    /// What the profile says of the op besides its name: sizes and clip.
    fn info(&self, output_shape: &[usize]) -> String;
    /// Multiply-adds per output value.
    fn macs_per_output(&self) -> usize;
    /// Runs on `input` into every value of `output`; `None` when the lengths do not fit.
    fn run_into(&self, input: &[f32], output: &mut [MaybeUninit<f32>]) -> Option<()>;
}

/// The op: a kernel and the output shape it writes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct KernelOp<K> {
    pub kernel: Arc<K>,
    pub output_shape: TVec<usize>,
}

impl<K: PlanKernel> KernelOp<K> {
    pub(crate) fn new(kernel: K, output_shape: TVec<usize>) -> Self {
        Self {
            kernel: Arc::new(kernel),
            output_shape,
        }
    }
}

// The weights are finite numbers from a model file: equality is what `PartialEq` says.
impl<K: PlanKernel> Eq for KernelOp<K> {}

impl<K: PlanKernel> Op for KernelOp<K> {
    fn name(&self) -> StaticName {
        K::OP_NAME.into()
    }

    fn info(&self) -> TractResult<Vec<String>> {
        Ok(vec![self.kernel.info(&self.output_shape)])
    }

    fn validation(&self) -> Validation {
        Validation::Rounding
    }

    op_as_typed_op!();
}

impl<K: PlanKernel> EvalOp for KernelOp<K> {
    op_out_of_plan!();

    fn eval(&self, _context: &EvalContext, inputs: TVec<TValue>) -> TractResult<TVec<TValue>> {
        eval_f32(K::OP_NAME, &inputs, &self.output_shape, |input, output| {
            self.kernel.run_into(input, output)
        })
    }
}

impl<K: PlanKernel> TypedOp for KernelOp<K> {
    fn output_facts(&self, inputs: &[&TypedFact]) -> TractResult<TVec<TypedFact>> {
        ensure!(inputs.len() == 1 && inputs[0].datum_type == f32::datum_type());
        Ok(tvec!(f32::fact(&self.output_shape)))
    }

    fn cost(&self, _inputs: &[&TypedFact]) -> TractResult<TVec<(Cost, TDim)>> {
        let macs = self.output_shape.iter().product::<usize>() * self.kernel.macs_per_output();
        Ok(tvec!((Cost::FMA(f32::datum_type()), macs.into())))
    }

    as_op!();
}

/// Runs an op of one f32 input into a fresh f32 tensor of `output_shape`: `run` fills it, `None` from
/// it is an error naming `op`.
fn eval_f32(
    op: &str,
    inputs: &TVec<TValue>,
    output_shape: &[usize],
    run: impl FnOnce(&[f32], &mut [MaybeUninit<f32>]) -> Option<()>,
) -> TractResult<TVec<TValue>> {
    let [input] = inputs.as_slice() else {
        bail!("{op} takes one input, got {}", inputs.len());
    };
    let input = input.try_as_plain_ram()?.as_slice::<f32>()?;
    // Not zeroed first (writing megabytes of zeros before every large layer cost more than the layer),
    // and in tract's own aligned storage (a `Vec` handed to tract is copied when it is not).
    // SAFETY: `uninitialized` asks that the values be written before they are read: `run` writes every
    // one through the `MaybeUninit` view below and reads none, and on `None` the tensor is dropped unread.
    let mut output = unsafe { Tensor::uninitialized::<f32>(output_shape)? };
    let len = output.len();
    let values = output.as_ptr_mut::<f32>()?.cast::<MaybeUninit<f32>>();
    // SAFETY: the tensor owns `len` f32 values at `values`, aligned, borrowed nowhere else while the
    // slice lives; seen as `MaybeUninit`, which is what they are.
    let values = unsafe { std::slice::from_raw_parts_mut(values, len) };
    if run(input, values).is_none() {
        bail!("{op}: {} input values do not fit its shape", input.len());
    }
    Ok(tvec!(output.into_tvalue()))
}
