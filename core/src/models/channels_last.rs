//! The pass that runs a depthwise convolution channels-last between the 1x1 convolutions around it
//! (MobileNetV2's inverted residual block: expand, depthwise, project), natively.
//!
//! Why: tract leaves the models' layers after the first channels-first (`[C, H, W]`), where our
//! depthwise sweeps each channel's plane on its own: its padding copy and per-channel work cost the most on
//! the small planes of many channels and at stride 2. Channels-last each output point is whole vectors
//! of channels, no padding copy: alone on the person detector's shapes it ran 2-7x faster (576 x 19x19 at
//! stride 2: 0.19 -> 0.03 ms; 96 x 150x150 at stride 2: 0.9 -> 0.36 ms), and at parity on the 75x75 plane at
//! stride 1 (BENCHMARKS.md). Our 1x1 op reads and writes either layout, so the block's two 1x1 ops take
//! the switch: the expansion writes channels-last, the projection reads it; the block's input and output
//! stay as they were.
//!
//! How: after the three rewrites, for each channels-first `DepthwiseOp` worth switching (`worth`)
//! whose input is a `PointwiseOp`'s channels-first output read by it alone, and whose output only
//! `PointwiseOp`s read (channels-first), one patch puts the three (or more) ops in their other layouts.

use std::sync::atomic::{AtomicBool, Ordering};

use tract_onnx::prelude::*;
use tract_onnx::tract_core::internal::*;

use super::depthwise::{DepthwiseOp, Geometry, Layout};
use super::pointwise::{Layouts, PointwiseOp};

static USE_OURS: AtomicBool = AtomicBool::new(true);

/// Whether models loaded from now on switch their blocks' depthwise convolutions to channels-last (the
/// default) or keep tract's layouts (comparisons).
pub fn use_ours(ours: bool) {
    USE_OURS.store(ours, Ordering::Relaxed);
}

/// Whether [`rewrite`] runs (after the 1x1 rewrite, which it needs).
pub(crate) fn ours() -> bool {
    USE_OURS.load(Ordering::Relaxed)
}

/// Switches what it can; returns how many depthwise convolutions it switched.
pub(crate) fn rewrite(model: &mut TypedModel) -> TractResult<usize> {
    let mut switched = 0;
    for id in model.eval_order()? {
        let Some(block) = block_at(model, id)? else {
            continue;
        };
        switch(model, &block)?;
        switched += 1;
    }
    if switched > 0 {
        model.compact()?;
    }
    Ok(switched)
}

/// Whether a channels-first depthwise convolution runs faster channels-last: everywhere but on large
/// planes at stride 1, where the two sweeps are at parity and the 1x1 ops' switch would cost more.
pub(crate) fn worth(geometry: &Geometry) -> bool {
    geometry.stride_hw != [1, 1] || geometry.output_hw[1] < 64
}

/// A block to switch: the expansion, the depthwise convolution, the projections reading it.
struct Block {
    expand: usize,
    depthwise: usize,
    projects: Vec<usize>,
}

fn block_at(model: &TypedModel, id: usize) -> TractResult<Option<Block>> {
    let node = model.node(id);
    let Some(depthwise) = node.op_as::<DepthwiseOp>() else {
        return Ok(None);
    };
    let g = depthwise.kernel.geometry();
    let input = node.inputs[0];
    let outputs = model.output_outlets()?;
    if g.layout != Layout::ChannelsFirst || !worth(g) || outputs.contains(&input) {
        return Ok(None);
    }
    let expand = model.node(input.node);
    let expands = expand
        .op_as::<PointwiseOp>()
        .is_some_and(|op| op.kernel.layouts().output == Layout::ChannelsFirst);
    let planes = [
        (input_shape(g), &expand.outputs[0].fact),
        (output_shape(g), &node.outputs[0].fact),
    ];
    let shapes_fit = planes.iter().all(|(plane, fact)| {
        fact.shape
            .as_concrete()
            .is_some_and(|dims| is_planes(dims, plane))
    });
    if !expands || !shapes_fit || model.outlet_successors(input).len() != 1 {
        return Ok(None);
    }
    let out = OutletId::new(id, 0);
    let readers = model.outlet_successors(out);
    let project = |reader: &InletId| {
        model
            .node(reader.node)
            .op_as::<PointwiseOp>()
            .is_some_and(|op| op.kernel.layouts().input == Layout::ChannelsFirst)
    };
    if outputs.contains(&out) || readers.is_empty() || !readers.iter().all(project) {
        return Ok(None);
    }
    Ok(Some(Block {
        expand: expand.id,
        depthwise: id,
        projects: readers.iter().map(|reader| reader.node).collect(),
    }))
}

/// `[C, H, W]` of the depthwise convolution's input.
fn input_shape(g: &Geometry) -> [usize; 3] {
    [g.channels, g.input_hw[0], g.input_hw[1]]
}

/// `[C, H', W']` of its output.
fn output_shape(g: &Geometry) -> [usize; 3] {
    [g.channels, g.output_hw[0], g.output_hw[1]]
}

/// Whether `dims` is `plane` after axes of size 1.
fn is_planes(dims: &[usize], plane: &[usize; 3]) -> bool {
    dims.len() >= 3 && dims[dims.len() - 3..] == plane[..] && dims[..dims.len() - 3].iter().all(|&d| d == 1)
}

/// `[1.., C, H, W]` as `[1.., H, W, C]`.
fn channels_last_shape(dims: &[usize]) -> TVec<usize> {
    let n = dims.len();
    let mut shape: TVec<usize> = dims[..n - 3].into();
    shape.extend([dims[n - 2], dims[n - 1], dims[n - 3]]);
    shape
}

/// One patch: the expansion writes channels-last, the depthwise convolution runs channels-last, each
/// projection reads channels-last; the projections' outputs (as before) replace theirs.
fn switch(model: &mut TypedModel, block: &Block) -> TractResult<()> {
    let mut patch = TypedModelPatch::new("cobotsense channels-last depthwise");
    let expand = model.node(block.expand);
    let expand_op = expand
        .op_as::<PointwiseOp>()
        .context("the block's expansion is a 1x1 op")?;
    let layouts = Layouts {
        input: expand_op.kernel.layouts().input,
        output: Layout::ChannelsLast,
    };
    let expanded = PointwiseOp::new(
        expand_op.kernel.in_layouts(layouts)?,
        channels_last_shape(&expand_op.output_shape),
    );
    let x = patch.tap_model(model, expand.inputs[0])?;
    let x = patch.wire_node(&expand.name, expanded, &[x])?;
    let depthwise = model.node(block.depthwise);
    let depthwise_op = depthwise
        .op_as::<DepthwiseOp>()
        .context("the block's depthwise op")?;
    let swept = DepthwiseOp::new(
        depthwise_op.kernel.in_layout(Layout::ChannelsLast)?,
        channels_last_shape(&depthwise_op.output_shape),
    );
    let x = patch.wire_node(&depthwise.name, swept, &x)?;
    for &id in &block.projects {
        let project = model.node(id);
        let op = project
            .op_as::<PointwiseOp>()
            .context("a projection is a 1x1 op")?;
        let layouts = Layouts {
            input: Layout::ChannelsLast,
            output: op.kernel.layouts().output,
        };
        let projected = PointwiseOp::new(op.kernel.in_layouts(layouts)?, op.output_shape.clone());
        let y = patch.wire_node(&project.name, projected, &x)?;
        patch.shunt_outside(model, OutletId::new(id, 0), y[0])?;
    }
    patch.apply(model)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_move_the_channels_last() {
        assert_eq!(
            channels_last_shape(&[1, 96, 150, 150]).as_slice(),
            &[1, 150, 150, 96]
        );
        assert_eq!(channels_last_shape(&[96, 19, 10]).as_slice(), &[19, 10, 96]);
        assert!(is_planes(&[1, 96, 19, 10], &[96, 19, 10]));
        assert!(is_planes(&[96, 19, 10], &[96, 19, 10]));
        assert!(!is_planes(&[2, 96, 19, 10], &[96, 19, 10]));
        assert!(!is_planes(&[96, 10, 19], &[96, 19, 10]));
    }

    #[test]
    fn only_large_planes_at_stride_one_stay_channels_first() {
        let geometry = |size, stride| {
            Geometry::new(
                Layout::ChannelsFirst,
                8,
                [size, size],
                [3, 3],
                [stride, stride],
                [1, 1],
                [1, 1],
            )
        };
        assert!(!worth(&geometry(75, 1).unwrap()));
        assert!(worth(&geometry(75, 2).unwrap()));
        assert!(worth(&geometry(38, 1).unwrap()));
        assert!(worth(&geometry(150, 2).unwrap()));
    }
}
