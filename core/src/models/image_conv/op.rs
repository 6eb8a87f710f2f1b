//! [`ImageConv`] as the op a plan runs ([`KernelOp`]): its name in profiles, what the profile says of it, its
//! cost.

use std::mem::MaybeUninit;

use super::kernel::ImageConv;
use crate::models::isa;
use crate::models::kernel_op::{KernelOp, PlanKernel};

/// Name of the operator in a plan's profile (`cargo bench --bench models`).
pub const OP_NAME: &str = "CobotsenseImageConv";

pub(crate) type ImageConvOp = KernelOp<ImageConv>;

impl PlanKernel for ImageConv {
    const OP_NAME: &'static str = OP_NAME;

    fn info(&self, _output_shape: &[usize]) -> String {
        let (g, clip) = (self.geometry(), self.clip());
        format!(
            "{} -> {} channels, input: {:?} kernel: {:?} strides: {:?} clip: [{}, {}], {}",
            g.channels,
            self.outputs(),
            g.input_hw,
            g.kernel_hw,
            g.stride_hw,
            clip.lo,
            clip.hi,
            isa::describe(self.isa())
        )
    }

    fn macs_per_output(&self) -> usize {
        let g = self.geometry();
        g.channels * g.kernel_hw[0] * g.kernel_hw[1]
    }

    fn run_into(&self, input: &[f32], output: &mut [MaybeUninit<f32>]) -> Option<()> {
        ImageConv::run_into(self, input, output)
    }
}
