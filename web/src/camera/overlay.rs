//! Drawing on the canvas over the video: the track's window and ellipse, detection boxes with label
//! and score, the top-3 labels, the box being dragged by hand, or the back-projection image.

use std::f64::consts::PI;

use cobotsense_core::models::{Detection, Prediction};
use cobotsense_core::vision::Plane;
use wasm_bindgen::{Clamped, JsValue};
use web_sys::{CanvasRenderingContext2d, ImageData};

use crate::tracking::TrackView;

/// What one overlay frame shows.
pub struct Scene<'a> {
    pub track: Option<&'a TrackView>,
    pub people: &'a [Detection],
    pub objects: &'a [Detection],
    pub labels: &'a [Prediction],
    pub dragging: Option<[f64; 4]>,
    pub backprojection: Option<&'a Plane>,
}

fn boxes(ctx: &CanvasRenderingContext2d, detections: &[Detection], colour: &str) -> Result<(), JsValue> {
    ctx.set_stroke_style_str(colour);
    ctx.set_fill_style_str(colour);
    ctx.set_line_width(2.0);
    for d in detections {
        let [x1, y1, x2, y2] = d.box_xyxy_px.map(f64::from);
        ctx.stroke_rect(x1, y1, x2 - x1, y2 - y1);
        ctx.fill_text(
            &format!("{} {:.2}", d.label, d.score),
            x1 + 3.0,
            (y1 - 4.0).max(12.0),
        )?;
    }
    Ok(())
}

pub fn draw(
    ctx: &CanvasRenderingContext2d,
    (width, height): (u32, u32),
    scene: &Scene,
) -> Result<(), JsValue> {
    let (w, h) = (f64::from(width), f64::from(height));
    ctx.clear_rect(0.0, 0.0, w, h);
    if let Some(plane) = scene.backprojection {
        let rgba: Vec<u8> = plane.data().iter().flat_map(|&v| [v, v, v, 255]).collect();
        let image = ImageData::new_with_u8_clamped_array_and_sh(Clamped(&rgba), width, height)?;
        ctx.put_image_data(&image, 0.0, 0.0)?;
    }
    ctx.set_font("bold 14px system-ui, sans-serif");
    boxes(ctx, scene.objects, "#ffb000")?;
    boxes(ctx, scene.people, "#33dd66")?;
    if let Some(track) = scene.track {
        let colour = if track.lost { "#ff4040" } else { "#ff40c0" };
        ctx.set_stroke_style_str(colour);
        ctx.set_line_width(1.5);
        ctx.set_line_dash(&js_sys::Array::of2(&6.into(), &4.into()))?;
        ctx.stroke_rect(
            f64::from(track.x),
            f64::from(track.y),
            f64::from(track.w),
            f64::from(track.h),
        );
        ctx.set_line_dash(&js_sys::Array::new())?;
        if let (Some(cx), Some(cy), Some(rw), Some(rh), Some(angle)) =
            (track.cx, track.cy, track.rw, track.rh, track.angle)
        {
            ctx.set_line_width(3.0);
            ctx.begin_path();
            ctx.ellipse(
                f64::from(cx),
                f64::from(cy),
                f64::from(rw / 2.0).max(1.0),
                f64::from(rh / 2.0).max(1.0),
                f64::from(angle).to_radians(),
                0.0,
                2.0 * PI,
            )?;
            ctx.stroke();
        }
    }
    if let Some([x, y, dw, dh]) = scene.dragging {
        ctx.set_stroke_style_str("#40c0ff");
        ctx.set_line_width(2.0);
        ctx.stroke_rect(x, y, dw, dh);
    }
    if !scene.labels.is_empty() {
        ctx.set_fill_style_str("rgba(0, 0, 0, 0.6)");
        ctx.fill_rect(0.0, 0.0, 300.0, 8.0 + 20.0 * scene.labels.len() as f64);
        ctx.set_fill_style_str("#ffffff");
        for (i, p) in scene.labels.iter().enumerate() {
            let name = p.label.split(',').next().unwrap_or(&p.label);
            ctx.fill_text(
                &format!("{:5.1} %  {name}", p.prob * 100.0),
                8.0,
                20.0 + 20.0 * i as f64,
            )?;
        }
    }
    Ok(())
}
