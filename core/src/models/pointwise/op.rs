//! [`Pointwise`] as the op a plan runs ([`KernelOp`]): its name in profiles, what the profile says of
//! it, its cost.

use std::mem::MaybeUninit;

use super::kernel::Pointwise;
use crate::models::kernel_op::{KernelOp, PlanKernel};

/// Name of the operator in a plan's profile (`cargo bench --bench models`).
pub const OP_NAME: &str = "CobotsensePointwise";

pub(crate) type PointwiseOp = KernelOp<Pointwise>;

impl PlanKernel for Pointwise {
    const OP_NAME: &'static str = OP_NAME;

    fn info(&self, output_shape: &[usize]) -> String {
        let (clip, layouts) = (self.clip(), self.layouts());
        format!(
            "{} -> {} channels, {:?} -> {:?}, output {:?}, clip: [{}, {}], {:?}",
            self.inputs(),
            self.outputs(),
            layouts.input,
            layouts.output,
            output_shape,
            clip.lo,
            clip.hi,
            self.isa()
        )
    }

    fn macs_per_output(&self) -> usize {
        self.inputs()
    }

    fn run_into(&self, input: &[f32], output: &mut [MaybeUninit<f32>]) -> Option<()> {
        Pointwise::run_into(self, input, output)
    }
}
