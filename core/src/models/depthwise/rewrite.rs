//! The pass over a decluttered model that puts [`DepthwiseOp`] in place of each f32 depthwise `Conv`
//! it can run (2-D, no dilation, constant weights), taking the `Max` / `Min` by constants that follow
//! it (ReLU6, ReLU) into the op's clip. Anything else stays tract's.

use std::sync::Arc;

use tract_onnx::prelude::*;
use tract_onnx::tract_core::ops::cnn::{Conv, KernelFormat};

use super::kernel::{Depthwise, Geometry, Layout};
use super::op::DepthwiseOp;
use crate::models::fusion::{constant, following_clip};

/// Replaces what it can; returns how many convolutions it replaced.
pub fn rewrite(model: &mut TypedModel) -> TractResult<usize> {
    let mut replaced = 0;
    for id in model.eval_order()? {
        let Some(found) = depthwise_at(model, id)? else {
            continue;
        };
        let node = model.node(id);
        let mut patch = TypedModelPatch::new("cobotsense depthwise");
        let image = patch.tap_model(model, node.inputs[0])?;
        let op = DepthwiseOp {
            kernel: Arc::new(found.kernel),
            output_shape: found.output_shape,
        };
        let wired = patch.wire_node(&node.name, op, &[image])?;
        patch.shunt_outside(model, OutletId::new(found.last, 0), wired[0])?;
        patch.apply(model)?;
        replaced += 1;
    }
    if replaced > 0 {
        model.compact()?;
    }
    Ok(replaced)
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
    let spec = &conv.pool_spec;
    let channels = spec.input_channels;
    let depthwise = conv.group == channels && spec.output_channels == channels && channels > 1;
    if !depthwise
        || conv.q_params.is_some()
        || conv.kernel_fmt != KernelFormat::OIHW
        || spec.kernel_shape.len() != 2
        || spec.dilations().iter().any(|&d| d != 1)
        || node.inputs.len() != 3
    {
        return Ok(None);
    }
    let input = model.outlet_fact(node.inputs[0])?;
    let (Some(shape), true) = (input.shape.as_concrete(), input.datum_type == f32::datum_type()) else {
        return Ok(None);
    };
    let format = spec.data_format;
    if shape.len() != 3 + usize::from(format.has_n()) {
        return Ok(None);
    }
    let (layout, hw) = if format.c_is_last() {
        (Layout::ChannelsLast, &shape[shape.len() - 3..shape.len() - 1])
    } else {
        (Layout::ChannelsFirst, &shape[shape.len() - 2..])
    };
    let padding = spec.computed_padding(hw);
    let pad = |f: fn(&_) -> usize| [f(&padding[0]), f(&padding[1])];
    let Ok(geometry) = Geometry::new(
        layout,
        channels,
        [hw[0], hw[1]],
        [spec.kernel_shape[0], spec.kernel_shape[1]],
        [spec.stride(0), spec.stride(1)],
        pad(|p| p.pad_before),
        pad(|p| p.pad_after),
    ) else {
        return Ok(None);
    };
    if geometry.output_hw != pad(|p| p.convoluted) {
        return Ok(None);
    }
    let (Some(kernel), Some(bias)) = (constant(model, node.inputs[1])?, constant(model, node.inputs[2])?)
    else {
        return Ok(None);
    };
    let bias = match bias.len() {
        1 => vec![bias[0]; channels],
        _ => bias,
    };
    let output_shape: TVec<usize> = match node.outputs[0].fact.shape.as_concrete() {
        Some(dims) => dims.into(),
        None => return Ok(None),
    };
    let (clip, last) = following_clip(model, id, &output_shape)?;
    let Ok(kernel) = Depthwise::new(geometry, &kernel, &bias, clip) else {
        return Ok(None);
    };
    Ok(Some(Found {
        kernel,
        output_shape,
        last,
    }))
}
