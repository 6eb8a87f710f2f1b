//! The 3D view's panel: canvas, controls, numbers; a requestAnimationFrame loop that uploads a fresh
//! cloud and draws.

use crate::clock::now_ms;
use std::cell::RefCell;
use std::rc::Rc;

use leptos::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use super::feed::CloudFeed;
use super::orbit::Orbit;
use super::renderer::{ColorBy, Renderer};
use crate::live::Rate;

/// What the panel and `window.cobotsense.state().cloud` report.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CloudStats {
    pub points: usize,
    /// "webgpu" | "webgl" once the renderer is up.
    pub backend: Option<&'static str>,
    pub build_ms: f64,
    pub render_ms: f64,
    pub fps: f64,
    /// Frame captured -> its cloud drawn, ms.
    pub refresh_delay_ms: f64,
    pub problem: Option<String>,
}

struct ViewState {
    renderer: Renderer,
    orbit: Orbit,
    framed: bool,
    packed: Vec<u8>,
    rate: Rate,
    drag: Option<(f64, f64, bool)>,
    /// Something changed since the last draw (a new cloud, the camera, the size, a setting): the view
    /// draws only then, so a software GPU is not kept busy redrawing the same picture.
    dirty: bool,
    last_settings: (f32, ColorBy),
}

/// The view's settings the loop reads.
#[derive(Clone, Copy)]
struct Controls {
    point_size: RwSignal<f32>,
    color_by: RwSignal<ColorBy>,
    live: RwSignal<bool>,
    stride: RwSignal<usize>,
}

fn run_loop(
    state: Rc<RefCell<ViewState>>,
    feed: Rc<RefCell<CloudFeed>>,
    stats: RwSignal<CloudStats>,
    controls: Controls,
    canvas: HtmlCanvasElement,
) {
    let Controls {
        point_size,
        color_by,
        live,
        stride,
    } = controls;
    type Frame = Closure<dyn FnMut(f64)>;
    let slot: Rc<RefCell<Option<Frame>>> = Rc::new(RefCell::new(None));
    let again = slot.clone();
    *slot.borrow_mut() = Some(Closure::new(move |_t: f64| {
        {
            let mut view = state.borrow_mut();
            let (width, height) = (
                canvas.client_width().max(1) as u32,
                canvas.client_height().max(1) as u32,
            );
            if (canvas.width(), canvas.height()) != (width, height) {
                canvas.set_width(width);
                canvas.set_height(height);
                view.dirty = true;
            }
            let settings = (point_size.get_untracked(), color_by.get_untracked());
            if settings != view.last_settings {
                view.last_settings = settings;
                view.dirty = true;
            }
            view.renderer.resize(width, height);
            let mut delay = None;
            {
                let mut feed = feed.borrow_mut();
                feed.wanted = live.get_untracked();
                feed.stride = stride.get_untracked();
                if feed.fresh {
                    let ViewState { renderer, packed, .. } = &mut *view;
                    renderer.upload(&feed.cloud, packed);
                    feed.fresh = false;
                    delay = Some(feed.captured_ms);
                    view.dirty = true;
                    if !view.framed
                        && let Some((lo, hi)) = feed.cloud.bounds()
                    {
                        view.orbit = Orbit::framing(lo, hi);
                        view.framed = true;
                    }
                    let (points, build_ms) = (feed.cloud.len(), feed.build_ms);
                    stats.update(|s| {
                        s.points = points;
                        s.build_ms = build_ms;
                    });
                }
            }
            if !view.dirty {
                drop(view);
                if let (Some(window), Some(callback)) = (web_sys::window(), again.borrow().as_ref()) {
                    let _ = window.request_animation_frame(callback.as_ref().unchecked_ref());
                }
                return;
            }
            view.dirty = false;
            let started = now_ms();
            let view_proj = view.orbit.view_proj(width as f32 / height as f32);
            let drawn =
                view.renderer
                    .render(&view_proj, point_size.get_untracked(), color_by.get_untracked());
            let finished = now_ms();
            view.rate.tick(finished / 1e3);
            let fps = view.rate.hz();
            stats.update(|s| {
                crate::vision_stats::smooth(&mut s.render_ms, finished - started);
                s.fps = fps;
                if let Some(captured) = delay {
                    s.refresh_delay_ms = finished - captured;
                }
                s.problem = drawn.err();
            });
        }
        if let (Some(window), Some(callback)) = (web_sys::window(), again.borrow().as_ref()) {
            let _ = window.request_animation_frame(callback.as_ref().unchecked_ref());
        }
    }));
    if let (Some(window), Some(callback)) = (web_sys::window(), slot.borrow().as_ref()) {
        let _ = window.request_animation_frame(callback.as_ref().unchecked_ref());
    }
    // The loop holds itself through `slot` and runs for the life of the page.
    std::mem::forget(slot);
}

#[component]
pub fn CloudPanel(
    feed: StoredValue<Rc<RefCell<CloudFeed>>, LocalStorage>,
    stats: RwSignal<CloudStats>,
) -> impl IntoView {
    let feed = feed.get_value();
    let canvas_ref = NodeRef::<leptos::html::Canvas>::new();
    let point_size = RwSignal::new(2.0f32);
    let color_by = RwSignal::new(ColorBy::Rgb);
    let live = RwSignal::new(false);
    let stride = RwSignal::new(super::feed::DEFAULT_STRIDE);
    let controls = Controls {
        point_size,
        color_by,
        live,
        stride,
    };
    let view_state: Rc<RefCell<Option<Rc<RefCell<ViewState>>>>> = Rc::default();
    let for_start = view_state.clone();
    Effect::new(move |started: Option<bool>| {
        if started == Some(true) {
            return true;
        }
        let Some(canvas) = canvas_ref.get() else {
            return false;
        };
        let (feed, slot) = (feed.clone(), for_start.clone());
        wasm_bindgen_futures::spawn_local(async move {
            canvas.set_width(canvas.client_width().max(1) as u32);
            canvas.set_height(canvas.client_height().max(1) as u32);
            match Renderer::new(canvas.clone()).await {
                Ok(renderer) => {
                    stats.update(|s| s.backend = Some(renderer.backend));
                    let state = Rc::new(RefCell::new(ViewState {
                        renderer,
                        orbit: Orbit::default(),
                        framed: false,
                        packed: Vec::new(),
                        rate: Rate::default(),
                        drag: None,
                        dirty: true,
                        last_settings: (0.0, ColorBy::Rgb),
                    }));
                    *slot.borrow_mut() = Some(state.clone());
                    run_loop(state, feed, stats, controls, canvas);
                }
                Err(problem) => stats.update(|s| s.problem = Some(problem)),
            }
        });
        true
    });
    let with_view = move |f: &dyn Fn(&mut ViewState)| {
        if let Some(state) = view_state.borrow().as_ref() {
            f(&mut state.borrow_mut());
        }
    };
    let (down, moved, up, wheel) = (with_view.clone(), with_view.clone(), with_view.clone(), with_view);
    view! {
        <div class="cloud-wrap">
            <canvas node_ref=canvas_ref class="cloud" title="drag: orbit, shift-drag: pan, wheel: zoom"
                on:mousedown=move |e: leptos::ev::MouseEvent| down(&|v| v.drag = Some((f64::from(e.client_x()), f64::from(e.client_y()), e.shift_key())))
                on:mousemove=move |e: leptos::ev::MouseEvent| moved(&|v| {
                    if let Some((x, y, pan)) = v.drag {
                        let (dx, dy) = ((f64::from(e.client_x()) - x) as f32, (f64::from(e.client_y()) - y) as f32);
                        if pan { v.orbit.pan(dx, dy, 400.0) } else { v.orbit.rotate(dx, dy) }
                        v.dirty = true;
                        v.drag = Some((f64::from(e.client_x()), f64::from(e.client_y()), pan));
                    }
                })
                on:mouseup=move |_| up(&|v| v.drag = None)
                on:wheel=move |e: leptos::ev::WheelEvent| {
                    e.prevent_default();
                    wheel(&|v| {
                        v.orbit.zoom(e.delta_y() as f32);
                        v.dirty = true;
                    });
                }></canvas>
        </div>
        <div class="controls">
            <button class="live" on:click=move |_| live.update(|l| *l = !*l)>
                {move || if live.get() { "stop live cloud" } else { "start live cloud" }}
            </button>
            <label>"every "
                <select on:change=move |e| if let Ok(v) = event_target_value(&e).parse() { stride.set(v) }>
                    <option value="4" selected>"4th pixel"</option>
                    <option value="2">"2nd pixel"</option>
                    <option value="1">"pixel"</option>
                </select>
            </label>
            <label>"point size "
                <input type="range" min="1" max="8" step="1" prop:value=move || point_size.get().to_string()
                    on:input=move |e| if let Ok(v) = event_target_value(&e).parse() { point_size.set(v) } />
            </label>
            <label>"colour "
                <select on:change=move |e| color_by.set(if event_target_value(&e) == "depth" { ColorBy::Depth } else { ColorBy::Rgb })>
                    <option value="rgb">"RGB"</option>
                    <option value="depth">"depth"</option>
                </select>
            </label>
        </div>
        <table class="values stats">
            <tr><th>"backend"</th><td data-field="backend">{move || stats.with(|s| s.backend.unwrap_or("starting…"))}</td>
                <th>"points"</th><td>{move || stats.with(|s| s.points.to_string())}</td></tr>
            <tr><th>"cloud build"</th><td>{move || stats.with(|s| format!("{:.1} ms", s.build_ms))}</td>
                <th>"render"</th><td>{move || stats.with(|s| format!("{:.1} ms", s.render_ms))}</td></tr>
            <tr><th>"FPS"</th><td>{move || stats.with(|s| format!("{:.0}", s.fps))}</td>
                <th>"refresh delay"</th><td>{move || stats.with(|s| format!("{:.0} ms", s.refresh_delay_ms))}</td></tr>
        </table>
        <p class="note">"Live pseudo-depth (seed 004): the camera frame's gray level as depth, fx = fy = 500 — a \
            picture of brightness, not a distance. Off until started: on a software GPU drawing it slows the camera."</p>
        {move || stats.with(|s| s.problem.clone()).map(|p| view! { <p class="flag bad">{p}</p> })}
    }
}
