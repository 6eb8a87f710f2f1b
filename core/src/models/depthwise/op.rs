//! The tract operator that runs a [`Depthwise`] in a plan: one input (the image), the weights, bias and
//! clip held by the op, the output shape fixed when it is made.

use std::sync::Arc;

use tract_onnx::prelude::*;
use tract_onnx::tract_core::internal::*;

use super::kernel::Depthwise;
use crate::models::fusion::eval_f32;

/// Name of the operator in a plan's profile (`cargo bench --bench models`).
pub const OP_NAME: &str = "CobotsenseDepthwise";

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DepthwiseOp {
    pub(super) kernel: Arc<Depthwise>,
    pub(super) output_shape: TVec<usize>,
}

// The weights are finite numbers from a model file: equality is what `PartialEq` says.
impl Eq for DepthwiseOp {}

impl Op for DepthwiseOp {
    fn name(&self) -> StaticName {
        OP_NAME.into()
    }

    fn info(&self) -> TractResult<Vec<String>> {
        let g = self.kernel.geometry();
        let clip = self.kernel.clip();
        Ok(vec![format!(
            "{:?} input: {:?} kernel: {:?} strides: {:?} pad: {:?} clip: [{}, {}]",
            g.layout, g.input_hw, g.kernel_hw, g.stride_hw, g.pad_before_hw, clip.lo, clip.hi
        )])
    }

    fn validation(&self) -> Validation {
        Validation::Rounding
    }

    op_as_typed_op!();
}

impl EvalOp for DepthwiseOp {
    op_out_of_plan!();

    fn eval(&self, _context: &EvalContext, inputs: TVec<TValue>) -> TractResult<TVec<TValue>> {
        eval_f32(OP_NAME, &inputs, &self.output_shape, |input, output| {
            self.kernel.run_into(input, output)
        })
    }
}

impl TypedOp for DepthwiseOp {
    fn output_facts(&self, inputs: &[&TypedFact]) -> TractResult<TVec<TypedFact>> {
        ensure!(inputs.len() == 1 && inputs[0].datum_type == f32::datum_type());
        Ok(tvec!(f32::fact(&self.output_shape)))
    }

    fn cost(&self, _inputs: &[&TypedFact]) -> TractResult<TVec<(Cost, TDim)>> {
        let g = self.kernel.geometry();
        let per_image = g.output_len() * g.kernel_hw[0] * g.kernel_hw[1];
        let images = self.output_shape.iter().product::<usize>() / g.output_len().max(1);
        Ok(tvec!((Cost::FMA(f32::datum_type()), (per_image * images).into())))
    }

    as_op!();
}
