//! The pass over a decluttered model that puts [`ImageConvOp`] in place of each f32 channels-last `Conv`
//! (one group) over at most [`MAX_INPUTS`] input channels, with the clip after it. Anything else stays
//! tract's.

use tract_onnx::prelude::*;
use tract_onnx::tract_core::ops::cnn::Conv;

use super::kernel::ImageConv;
use super::op::ImageConvOp;
use crate::models::depthwise::Layout;
use crate::models::fusion::{conv_parts, following_clip, replace_each};

/// Most input channels this op takes: an image's (RGB, RGBA); wider inputs are tract's products' job.
pub const MAX_INPUTS: usize = 4;

/// Replaces what it can; returns how many convolutions it replaced.
pub(crate) fn rewrite(model: &mut TypedModel) -> TractResult<usize> {
    replace_each(model, |model, id| {
        Ok(image_conv_at(model, id)?
            .map(|(kernel, output_shape, last)| (ImageConvOp::new(kernel, output_shape), last)))
    })
}

fn image_conv_at(model: &TypedModel, id: usize) -> TractResult<Option<(ImageConv, TVec<usize>, usize)>> {
    let node = model.node(id);
    let Some(conv) = node.op_as::<Conv>() else {
        return Ok(None);
    };
    if conv.group != 1 || conv.pool_spec.input_channels > MAX_INPUTS {
        return Ok(None);
    }
    let Some(parts) = conv_parts(model, node, conv)? else {
        return Ok(None);
    };
    if parts.geometry.layout != Layout::ChannelsLast {
        return Ok(None);
    }
    let (clip, last) = following_clip(model, id, &parts.output_shape)?;
    let outputs = conv.pool_spec.output_channels;
    let Ok(kernel) = ImageConv::new(parts.geometry, outputs, &parts.kernel, &parts.bias, clip) else {
        return Ok(None);
    };
    Ok(Some((kernel, parts.output_shape, last)))
}
