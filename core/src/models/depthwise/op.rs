//! [`Depthwise`] as the op a plan runs ([`KernelOp`]): its name in profiles, what the profile says of it, its
//! cost.

use std::mem::MaybeUninit;

use super::kernel::Depthwise;
use crate::models::isa;
use crate::models::kernel_op::{KernelOp, PlanKernel};

/// Name of the operator in a plan's profile (`cargo bench --bench models`).
pub const OP_NAME: &str = "CobotsenseDepthwise";

pub(crate) type DepthwiseOp = KernelOp<Depthwise>;

impl PlanKernel for Depthwise {
    const OP_NAME: &'static str = OP_NAME;

    fn info(&self, _output_shape: &[usize]) -> String {
        let (g, clip) = (self.geometry(), self.clip());
        format!(
            "{:?} input: {:?} kernel: {:?} strides: {:?} pad: {:?} clip: [{}, {}], {}",
            g.layout,
            g.input_hw,
            g.kernel_hw,
            g.stride_hw,
            g.pad_before_hw,
            clip.lo,
            clip.hi,
            isa::describe(self.isa())
        )
    }

    fn macs_per_output(&self) -> usize {
        let g = self.geometry();
        g.kernel_hw[0] * g.kernel_hw[1]
    }

    fn run_into(&self, input: &[f32], output: &mut [MaybeUninit<f32>]) -> Option<()> {
        Depthwise::run_into(self, input, output)
    }
}
