//! The pass over a decluttered model that puts [`DepthwiseOp`] in place of each f32 depthwise `Conv`
//! it can run (2-D, no dilation, constant weights), taking the `Max` / `Min` by constants that follow
//! it (ReLU6, ReLU) into the op's clip. Anything else stays tract's.

use tract_onnx::prelude::*;
use tract_onnx::tract_core::ops::cnn::Conv;

use super::kernel::Depthwise;
use super::op::DepthwiseOp;
use crate::models::fusion::{conv_parts, following_clip, replace_each};

/// Replaces what it can; returns how many convolutions it replaced.
pub(crate) fn rewrite(model: &mut TypedModel) -> TractResult<usize> {
    replace_each(model, |model, id| {
        Ok(depthwise_at(model, id)?.map(|found| {
            let op = DepthwiseOp::new(found.kernel, found.output_shape);
            (op, found.last)
        }))
    })
}

/// A convolution this module runs: its kernel, output shape, and the last node it stands for (the
/// convolution, or the clip after it).
struct Found {
    kernel: Depthwise,
    output_shape: TVec<usize>,
    last: usize,
}

fn depthwise_at(model: &TypedModel, id: usize) -> TractResult<Option<Found>> {
    let node = model.node(id);
    let Some(conv) = node.op_as::<Conv>() else {
        return Ok(None);
    };
    let channels = conv.pool_spec.input_channels;
    let depthwise = conv.group == channels && conv.pool_spec.output_channels == channels && channels > 1;
    if !depthwise {
        return Ok(None);
    }
    let Some(parts) = conv_parts(model, node, conv)? else {
        return Ok(None);
    };
    let (clip, last) = following_clip(model, id, &parts.output_shape)?;
    let Ok(kernel) = Depthwise::new(parts.geometry, &parts.kernel, &parts.bias, clip) else {
        return Ok(None);
    };
    Ok(Some(Found {
        kernel,
        output_shape: parts.output_shape,
        last,
    }))
}
