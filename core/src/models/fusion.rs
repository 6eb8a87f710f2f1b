//! What the model rewrites (`depthwise`, `image_conv`, `pointwise`) share: reading constants and a
//! `Conv`'s parts, finding the bias and clip that follow a node so they can be folded into our op, and
//! putting our ops in place (the op itself: `kernel_op.rs`).

use tract_onnx::prelude::*;
use tract_onnx::tract_core::ops::binary::TypedBinOp;
use tract_onnx::tract_core::ops::cnn::{Conv, KernelFormat};
#[cfg(any(
    target_arch = "x86_64",
    all(target_arch = "wasm32", target_feature = "simd128")
))]
use tract_onnx::tract_core::ops::math::Add;
use tract_onnx::tract_core::ops::math::{Max, Min};

use super::depthwise::{Clip, Geometry, Layout};

/// The values of a constant f32 input, or `None` when it is not one.
pub(crate) fn constant(model: &TypedModel, outlet: OutletId) -> TractResult<Option<Vec<f32>>> {
    let fact = model.outlet_fact(outlet)?;
    let Some(tensor) = &fact.konst else {
        return Ok(None);
    };
    if tensor.datum_type() != f32::datum_type() {
        return Ok(None);
    }
    Ok(Some(tensor.try_as_plain_ram()?.as_slice::<f32>()?.to_vec()))
}

/// The clip made by the `Max` / `Min` nodes by a single constant that follow node `id` one after
/// another (each the only reader of the one before, none a model output, none changing the shape),
/// and the last of them (`id` itself where none follows).
pub(crate) fn following_clip(model: &TypedModel, id: usize, shape: &[usize]) -> TractResult<(Clip, usize)> {
    let mut clip = Clip::NONE;
    let mut last = id;
    while let Some((next, slot)) = single_reader(model, last)? {
        let Some(TypedBinOp(bin, _)) = next.op_as::<TypedBinOp>() else {
            break;
        };
        let other = next.inputs[1 - slot.min(1)];
        let same_shape = next.outputs[0].fact.shape.as_concrete() == Some(shape);
        let Some(value) = scalar(model, other)? else {
            break;
        };
        if !same_shape || next.inputs.len() != 2 {
            break;
        }
        clip = if bin.is::<Max>() {
            clip.then_max(value)
        } else if bin.is::<Min>() {
            clip.then_min(value)
        } else {
            break;
        };
        last = next.id;
    }
    Ok((clip, last))
}

/// The value of a constant holding one f32, or `None`.
fn scalar(model: &TypedModel, outlet: OutletId) -> TractResult<Option<f32>> {
    Ok(
        constant(model, outlet)?.and_then(|values| match values.as_slice() {
            [value] => Some(*value),
            _ => None,
        }),
    )
}

/// The only reader of node `id`'s output, when it is one node, and that output is not a model output.
fn single_reader(model: &TypedModel, id: usize) -> TractResult<Option<(&TypedNode, usize)>> {
    let outlet = OutletId::new(id, 0);
    if model.output_outlets()?.contains(&outlet) {
        return Ok(None);
    }
    let [reader] = model.outlet_successors(outlet) else {
        return Ok(None);
    };
    Ok(Some((model.node(reader.node), reader.slot)))
}

/// The per-channel bias added to node `id`'s output (`channels` along its axis `channel_axis`) by the
/// `Add` of a constant that reads it (alone), and that node; `None` where no such `Add` follows. (Where
/// its user `pointwise` is built: x86-64, wasm32 with SIMD128.)
#[cfg(any(
    target_arch = "x86_64",
    all(target_arch = "wasm32", target_feature = "simd128")
))]
pub(crate) fn following_bias(
    model: &TypedModel,
    id: usize,
    channels: usize,
    channel_axis: usize,
    shape: &[usize],
) -> TractResult<Option<(Vec<f32>, usize)>> {
    let Some((next, slot)) = single_reader(model, id)? else {
        return Ok(None);
    };
    let Some(TypedBinOp(bin, _)) = next.op_as::<TypedBinOp>() else {
        return Ok(None);
    };
    if !bin.is::<Add>() || next.inputs.len() != 2 || next.outputs[0].fact.shape.as_concrete() != Some(shape) {
        return Ok(None);
    }
    let other = next.inputs[1 - slot.min(1)];
    let bias_shape = model
        .outlet_fact(other)?
        .shape
        .as_concrete()
        .map(<[usize]>::to_vec);
    let per_channel = bias_shape.is_some_and(|dims| {
        dims.len() == shape.len()
            && dims.get(channel_axis) == Some(&channels)
            && dims
                .iter()
                .enumerate()
                .all(|(axis, &d)| axis == channel_axis || d == 1)
    });
    if !per_channel {
        return Ok(None);
    }
    Ok(constant(model, other)?.map(|bias| (bias, next.id)))
}

/// What our convolution ops need of a tract `Conv`: its geometry (`channels` the input's), the kernel
/// `[out][in / group][kh][kw]`, one bias per output channel, and the output shape.
pub(crate) struct ConvParts {
    pub geometry: Geometry,
    pub kernel: Vec<f32>,
    pub bias: Vec<f32>,
    pub output_shape: TVec<usize>,
}

/// The parts of an f32, 2-D, undilated `Conv` with an OIHW kernel and constant weights and bias, on an
/// input of known shape; `None` for any other.
pub(crate) fn conv_parts(
    model: &TypedModel,
    node: &TypedNode,
    conv: &Conv,
) -> TractResult<Option<ConvParts>> {
    let spec = &conv.pool_spec;
    if conv.q_params.is_some()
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
        spec.input_channels,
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
    let outputs = spec.output_channels;
    let bias = match bias.len() {
        1 => vec![bias[0]; outputs],
        _ => bias,
    };
    let Some(output_shape) = node.outputs[0].fact.shape.as_concrete() else {
        return Ok(None);
    };
    Ok(Some(ConvParts {
        geometry,
        kernel,
        bias,
        output_shape: output_shape.into(),
    }))
}

/// Puts an op of ours in place of every node `find` answers for, in evaluation order: `find` gives the op
/// (reading the node's first input) and the last node it stands for (the node itself, or the bias / clip
/// after it), whose output the op's replaces. Returns how many it replaced.
pub(crate) fn replace_each<O: TypedOp>(
    model: &mut TypedModel,
    find: impl Fn(&TypedModel, usize) -> TractResult<Option<(O, usize)>>,
) -> TractResult<usize> {
    let mut replaced = 0;
    for id in model.eval_order()? {
        let Some((op, last)) = find(model, id)? else {
            continue;
        };
        let node = model.node(id);
        let mut patch = TypedModelPatch::new(format!("cobotsense {}", op.name()));
        let input = patch.tap_model(model, node.inputs[0])?;
        let wired = patch.wire_node(&node.name, op, &[input])?;
        patch.shunt_outside(model, OutletId::new(last, 0), wired[0])?;
        patch.apply(model)?;
        replaced += 1;
    }
    if replaced > 0 {
        model.compact()?;
    }
    Ok(replaced)
}
