//! The pass over a decluttered model that puts [`PointwiseOp`] in place of each f32 `EinSum`
//! `image x [o, i] -> output` whose weights are constant: a 1x1 convolution, the image's channels `i`
//! first or last of its axes and the output's `o` likewise, the plane's axes in the same order in both
//! (axes of size 1 anywhere: `[i, h, w] x [o, i] -> [o, h, w]` natively; in wasm32 tract's declutter
//! leaves `[h, w, i] -> [o, h, w]` and `[i, h, w] -> [h, w, o]`), with the bias `Add` and the `Max` /
//! `Min` by constants after it. Anything else stays tract's, products over a single pixel included.

use tract_onnx::prelude::*;
use tract_onnx::tract_core::ops::einsum::EinSum;

use super::kernel::{Layout, Layouts, Pointwise};
use super::op::PointwiseOp;
use crate::models::fusion::{constant, following_bias, following_clip, replace_each};

/// Replaces what it can; returns how many products it replaced.
pub(crate) fn rewrite(model: &mut TypedModel) -> TractResult<usize> {
    replace_each(model, |model, id| {
        Ok(pointwise_at(model, id)?
            .map(|(kernel, output_shape, last)| (PointwiseOp::new(kernel, output_shape), last)))
    })
}

/// Where a 1x1 convolution's channels lie: the image's layout and the output's, and each one's channel
/// axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct ChannelAxes {
    layouts: Layouts,
    input: usize,
    output: usize,
}

/// The channel axes of an einsum `image x [o, i] -> output` that is a 1x1 convolution, whatever its
/// letters; `None` for any other einsum.
fn einsum_channel_axes(
    einsum: &EinSum,
    image_shape: &[usize],
    output_shape: &[usize],
) -> Option<ChannelAxes> {
    let (inputs, outputs) = einsum.axes.to_strs();
    let ([image, weights], [output]) = (inputs.as_slice(), outputs.as_slice()) else {
        return None;
    };
    channel_axes([image, weights, output], image_shape, output_shape)
}

/// The channel axes of `image x weights -> output` (each axis a letter) that is a 1x1 convolution:
/// `weights` is `[o, i]`, every axis of `image` but `i` is in `output` and every axis of `output` but
/// `o` in `image` (axes of size 1 aside), in the same order, and `i` / `o` first or last of the axes
/// holding more than one value. `None` for anything else, and for a single pixel.
fn channel_axes(
    [image, weights, output]: [&str; 3],
    image_shape: &[usize],
    output_shape: &[usize],
) -> Option<ChannelAxes> {
    let (image, weights, output): (Vec<char>, Vec<char>, Vec<char>) = (
        image.chars().collect(),
        weights.chars().collect(),
        output.chars().collect(),
    );
    let &[o, i] = weights.as_slice() else {
        return None;
    };
    let distinct = |axes: &[char]| axes.iter().enumerate().all(|(n, a)| !axes[..n].contains(a));
    if o == i || image.contains(&o) || output.contains(&i) || !distinct(&image) || !distinct(&output) {
        return None;
    }
    if image.len() != image_shape.len() || output.len() != output_shape.len() {
        return None;
    }
    // The axes that hold more than one value, channels kept whatever their size.
    let kept = |axes: &[char], shape: &[usize], channels: char| -> Vec<char> {
        axes.iter()
            .zip(shape)
            .filter(|&(&axis, &size)| axis == channels || size != 1)
            .map(|(&axis, _)| axis)
            .collect()
    };
    let (image_axes, output_axes) = (kept(&image, image_shape, i), kept(&output, output_shape, o));
    let plane = |axes: &[char], channels: char| -> Vec<char> {
        axes.iter().copied().filter(|&a| a != channels).collect()
    };
    let image_plane = plane(&image_axes, i);
    // A single pixel is a matrix-vector product: tract's kernels for those fill their vectors.
    if image_plane.is_empty() || image_plane != plane(&output_axes, o) {
        return None;
    }
    let layout = |axes: &[char], channels: char| match axes {
        [first, ..] if *first == channels => Some(Layout::ChannelsFirst),
        [.., last] if *last == channels => Some(Layout::ChannelsLast),
        _ => None,
    };
    Some(ChannelAxes {
        layouts: Layouts {
            input: layout(&image_axes, i)?,
            output: layout(&output_axes, o)?,
        },
        input: image.iter().position(|&a| a == i)?,
        output: output.iter().position(|&a| a == o)?,
    })
}

type Found = (Pointwise, TVec<usize>, usize);

fn pointwise_at(model: &TypedModel, id: usize) -> TractResult<Option<Found>> {
    let node = model.node(id);
    let Some(einsum) = node.op_as::<EinSum>() else {
        return Ok(None);
    };
    if einsum.q_params.is_some() || einsum.operating_dt != f32::datum_type() || node.inputs.len() != 2 {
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
    let Some(axes) = einsum_channel_axes(einsum, image_shape, &output_shape) else {
        return Ok(None);
    };
    let (inputs, outputs) = (image_shape[axes.input], output_shape[axes.output]);
    let (bias, after_bias) = match following_bias(model, id, outputs, axes.output, &output_shape)? {
        Some(found) => found,
        None => (vec![0.0; outputs], id),
    };
    let (clip, last) = following_clip(model, after_bias, &output_shape)?;
    let Ok(kernel) = Pointwise::with_layouts(inputs, outputs, &weights, &bias, clip, axes.layouts) else {
        return Ok(None);
    };
    Ok(Some((kernel, output_shape, last)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use Layout::{ChannelsFirst as First, ChannelsLast as Last};

    fn axes(spec: [&str; 3], image: &[usize], output: &[usize]) -> Option<(Layout, Layout, usize, usize)> {
        channel_axes(spec, image, output).map(|a| (a.layouts.input, a.layouts.output, a.input, a.output))
    }

    #[test]
    fn the_layouts_tract_leaves_are_1x1_convolutions() {
        // Natively, and the two that switch layout in wasm32.
        assert_eq!(
            axes(["ihw", "oi", "ohw"], &[16, 9, 9], &[96, 9, 9]),
            Some((First, First, 0, 0))
        );
        assert_eq!(
            axes(["hwi", "oi", "ohw"], &[9, 9, 16], &[96, 9, 9]),
            Some((Last, First, 2, 0))
        );
        assert_eq!(
            axes(["ihw", "oi", "hwo"], &[96, 9, 9], &[9, 9, 24]),
            Some((First, Last, 0, 2))
        );
        // Axes of size 1 anywhere.
        assert_eq!(
            axes(["nhwi", "oi", "ohw"], &[1, 9, 9, 32], &[16, 9, 9]),
            Some((Last, First, 3, 0))
        );
        assert_eq!(
            axes(["ihw", "oi", "nhwo"], &[64, 5, 5], &[1, 5, 5, 12]),
            Some((First, Last, 0, 3))
        );
        assert_eq!(
            axes(["iab", "oi", "oab"], &[8, 1, 7], &[4, 1, 7]),
            Some((First, First, 0, 0))
        );
    }

    #[test]
    fn anything_else_stays_tracts() {
        // A single pixel: a matrix-vector product.
        assert_eq!(axes(["ihw", "oi", "noh"], &[128, 1, 1], &[1, 24, 1]), None);
        assert_eq!(axes(["ni", "oi", "no"], &[1, 1280], &[1, 1000]), None);
        // Weights `[i, o]`, a summed plane axis, a transposed plane, channels in the middle, repeats.
        assert_eq!(axes(["ihw", "io", "ohw"], &[16, 9, 9], &[96, 9, 9]), None);
        assert_eq!(axes(["ihw", "oi", "oh"], &[16, 9, 9], &[96, 9]), None);
        assert_eq!(axes(["ihw", "oi", "owh"], &[16, 9, 7], &[96, 7, 9]), None);
        assert_eq!(axes(["hiw", "oi", "ohw"], &[9, 16, 9], &[96, 9, 9]), None);
        assert_eq!(axes(["ihh", "oi", "ohh"], &[16, 9, 9], &[96, 9, 9]), None);
        // Shapes that do not fit the letters.
        assert_eq!(axes(["ihw", "oi", "ohw"], &[16, 9], &[96, 9, 9]), None);
    }
}
