//! Reading the files dropped on (or picked for) the 3D view: bytes through `File.arrayBuffer()`, colour
//! images decoded by the browser (`createImageBitmap`) to RGBA, gathered in `DepthFiles`.

use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;
use web_sys::{File, FileList};

use super::depth_files::{DepthFiles, FileKind, Rgba, kind_of};
use crate::canvas::{context_2d, new_canvas};

pub fn files_of(list: Option<FileList>) -> Vec<File> {
    let Some(list) = list else { return Vec::new() };
    (0..list.length()).filter_map(|i| list.get(i)).collect()
}

async fn bytes(file: &File) -> Result<Vec<u8>, String> {
    let buffer = JsFuture::from(file.array_buffer())
        .await
        .map_err(|e| format!("cannot read {}: {e:?}", file.name()))?;
    Ok(js_sys::Uint8Array::new(&buffer).to_vec())
}

async fn rgba(file: &File) -> Result<Rgba, String> {
    let fail = |what: &str| format!("cannot decode {} ({what})", file.name());
    let window = web_sys::window().ok_or_else(|| fail("no window"))?;
    let promise = window
        .create_image_bitmap_with_blob(file)
        .map_err(|_| fail("not an image"))?;
    let bitmap: web_sys::ImageBitmap = JsFuture::from(promise)
        .await
        .map_err(|_| fail("not an image the browser reads"))?
        .dyn_into()
        .map_err(|_| fail("not a bitmap"))?;
    let (width, height) = (bitmap.width(), bitmap.height());
    let canvas = new_canvas(width, height).map_err(|_| fail("no canvas"))?;
    let context = context_2d(&canvas, true).map_err(|_| fail("no 2d context"))?;
    context
        .draw_image_with_image_bitmap(&bitmap, 0.0, 0.0)
        .map_err(|_| fail("cannot draw"))?;
    let data = context
        .get_image_data(0.0, 0.0, f64::from(width), f64::from(height))
        .map_err(|_| fail("cannot read pixels"))?;
    Ok(Rgba {
        width: width as usize,
        height: height as usize,
        pixels: data.data().0,
    })
}

/// Adds each file to `into`; returns the problems, for people.
pub async fn read_into(files: Vec<File>, into: &mut DepthFiles) -> Vec<String> {
    let mut problems = Vec::new();
    for file in files {
        let name = file.name();
        let added = match kind_of(&name) {
            FileKind::Intrinsics => match bytes(&file).await {
                Ok(b) => into.add_intrinsics(&name, &String::from_utf8_lossy(&b)),
                Err(e) => Err(e),
            },
            FileKind::Png => match bytes(&file).await {
                Ok(b) if into.add_png(&name, &b) => Ok(()),
                Ok(_) => rgba(&file).await.map(|c| into.add_color(&name, c)),
                Err(e) => Err(e),
            },
            FileKind::Image => rgba(&file).await.map(|c| into.add_color(&name, c)),
            FileKind::Unknown => Err(format!(
                "{name}: not a depth PNG, intrinsics JSON or colour image"
            )),
        };
        if let Err(problem) = added {
            problems.push(problem);
        }
    }
    problems
}
