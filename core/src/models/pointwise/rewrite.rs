//! The pass over a decluttered model that puts [`PointwiseOp`] in place of each f32 `EinSum`
//! `[i, h, w] x [o, i] -> [o, h, w]` whose weights are constant (a 1x1 convolution on channels-first
//! planes), with the bias `Add` and the `Max` / `Min` by constants after it. Anything else stays tract's.

use tract_onnx::prelude::*;
use tract_onnx::tract_core::ops::einsum::EinSum;

use super::kernel::Pointwise;
use super::op::PointwiseOp;
use crate::models::fusion::{constant, following_bias, following_clip, replace_each};

/// Replaces what it can; returns how many products it replaced.
pub(crate) fn rewrite(model: &mut TypedModel) -> TractResult<usize> {
    replace_each(model, |model, id| {
        Ok(pointwise_at(model, id)?
            .map(|(kernel, output_shape, last)| (PointwiseOp::new(kernel, output_shape), last)))
    })
}

/// Whether an einsum is `[i, a, b] x [o, i] -> [o, a, b]`, whatever its letters.
fn is_channels_first_1x1(einsum: &EinSum) -> bool {
    let (inputs, outputs) = einsum.axes.to_strs();
    let chars = |s: &String| s.chars().collect::<Vec<char>>();
    match (inputs.as_slice(), outputs.as_slice()) {
        ([image, weights], [output]) => {
            let (image, weights, output) = (chars(image), chars(weights), chars(output));
            matches!((image.as_slice(), weights.as_slice(), output.as_slice()),
                ([i, a, b], [o, i2], [o2, a2, b2]) if i == i2 && o == o2 && a == a2 && b == b2 && i != o)
        }
        _ => false,
    }
}

type Found = (Pointwise, TVec<usize>, usize);

fn pointwise_at(model: &TypedModel, id: usize) -> TractResult<Option<Found>> {
    let node = model.node(id);
    let Some(einsum) = node.op_as::<EinSum>() else {
        return Ok(None);
    };
    if einsum.q_params.is_some()
        || einsum.operating_dt != f32::datum_type()
        || node.inputs.len() != 2
        || !is_channels_first_1x1(einsum)
    {
        return Ok(None);
    }
    let image = model.outlet_fact(node.inputs[0])?;
    let (Some(image_shape), Some(weights)) = (image.shape.as_concrete(), constant(model, node.inputs[1])?)
    else {
        return Ok(None);
    };
    let Some(output_shape) = node.outputs[0].fact.shape.as_concrete() else {
        return Ok(None);
    };
    let output_shape: TVec<usize> = output_shape.into();
    let (inputs, outputs) = (image_shape[0], output_shape[0]);
    let (bias, after_bias) = match following_bias(model, id, outputs, &output_shape)? {
        Some(found) => found,
        None => (vec![0.0; outputs], id),
    };
    let (clip, last) = following_clip(model, after_bias, &output_shape)?;
    let Ok(kernel) = Pointwise::new(inputs, outputs, &weights, &bias, clip) else {
        return Ok(None);
    };
    Ok(Some((kernel, output_shape, last)))
}
