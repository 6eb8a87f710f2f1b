//! Saving files from the page: text (CSV, SVG) and an SVG rendered to PNG, through a blob URL and a
//! temporary `<a download>`.

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{Blob, BlobPropertyBag, HtmlAnchorElement, HtmlImageElement, Url};

use crate::canvas::{context_2d, new_canvas};

fn blob(text: &str, mime: &str) -> Result<Blob, JsValue> {
    let parts = js_sys::Array::of1(&JsValue::from_str(text));
    let options = BlobPropertyBag::new();
    options.set_type(mime);
    Blob::new_with_str_sequence_and_options(&parts, &options)
}

fn save_blob(blob: &Blob, file_name: &str) -> Result<(), JsValue> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let url = Url::create_object_url_with_blob(blob)?;
    let anchor: HtmlAnchorElement = document.create_element("a")?.dyn_into()?;
    anchor.set_href(&url);
    anchor.set_download(file_name);
    anchor.click();
    Url::revoke_object_url(&url)
}

/// Saves `text` as `file_name`.
pub fn save_text(file_name: &str, mime: &str, text: &str) -> Result<(), JsValue> {
    save_blob(&blob(text, mime)?, file_name)
}

/// Renders `svg` (a standalone document, `width`×`height`) into a canvas and saves it as PNG.
pub fn save_svg_as_png(file_name: &str, svg: &str, width: u32, height: u32) -> Result<(), JsValue> {
    let url = Url::create_object_url_with_blob(&blob(svg, "image/svg+xml")?)?;
    let image = HtmlImageElement::new()?;
    let (name, for_load, for_url) = (file_name.to_owned(), image.clone(), url.clone());
    let on_load = Closure::once_into_js(move || {
        let saved = (|| -> Result<(), JsValue> {
            let canvas = new_canvas(width, height)?;
            let context = context_2d(&canvas, false)?;
            context.set_fill_style_str("#fff");
            context.fill_rect(0.0, 0.0, f64::from(width), f64::from(height));
            context.draw_image_with_html_image_element(&for_load, 0.0, 0.0)?;
            Url::revoke_object_url(&for_url)?;
            let on_blob = Closure::once_into_js(move |png: Option<Blob>| {
                if let Some(png) = png
                    && let Err(error) = save_blob(&png, &name)
                {
                    leptos::logging::error!("cannot save {name}: {error:?}");
                }
            });
            canvas.to_blob(on_blob.unchecked_ref())
        })();
        if let Err(error) = saved {
            leptos::logging::error!("cannot render the plot to PNG: {error:?}");
        }
    });
    image.set_onload(Some(on_load.unchecked_ref()));
    image.set_src(&url);
    Ok(())
}
