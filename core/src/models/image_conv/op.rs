//! The tract operator that runs an [`ImageConv`] in a plan: one input (the image), the weights, bias and
//! clip held by the op.

use std::sync::Arc;

use tract_onnx::prelude::*;
use tract_onnx::tract_core::internal::*;

use super::kernel::ImageConv;
use crate::models::fusion::eval_f32;

/// Name of the operator in a plan's profile (`cargo bench --bench models`).
pub const OP_NAME: &str = "CobotsenseImageConv";

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ImageConvOp {
    pub(super) kernel: Arc<ImageConv>,
    pub(super) output_shape: TVec<usize>,
}

// The weights are finite numbers from a model file: equality is what `PartialEq` says.
impl Eq for ImageConvOp {}

impl Op for ImageConvOp {
    fn name(&self) -> StaticName {
        OP_NAME.into()
    }

    fn info(&self) -> TractResult<Vec<String>> {
        let (g, clip) = (self.kernel.geometry(), self.kernel.clip());
        Ok(vec![format!(
            "{} -> {} channels, input: {:?} kernel: {:?} strides: {:?} clip: [{}, {}]",
            g.channels,
            self.kernel.outputs(),
            g.input_hw,
            g.kernel_hw,
            g.stride_hw,
            clip.lo,
            clip.hi
        )])
    }

    fn validation(&self) -> Validation {
        Validation::Rounding
    }

    op_as_typed_op!();
}

impl EvalOp for ImageConvOp {
    op_out_of_plan!();

    fn eval(&self, _context: &EvalContext, inputs: TVec<TValue>) -> TractResult<TVec<TValue>> {
        eval_f32(OP_NAME, &inputs, &self.output_shape, |input, output| {
            self.kernel.run_into(input, output)
        })
    }
}

impl TypedOp for ImageConvOp {
    fn output_facts(&self, inputs: &[&TypedFact]) -> TractResult<TVec<TypedFact>> {
        ensure!(inputs.len() == 1 && inputs[0].datum_type == f32::datum_type());
        Ok(tvec!(f32::fact(&self.output_shape)))
    }

    fn cost(&self, _inputs: &[&TypedFact]) -> TractResult<TVec<(Cost, TDim)>> {
        let g = self.kernel.geometry();
        let macs = self.output_shape.iter().product::<usize>() * g.channels * g.kernel_hw[0] * g.kernel_hw[1];
        Ok(tvec!((Cost::FMA(f32::datum_type()), macs.into())))
    }

    as_op!();
}
