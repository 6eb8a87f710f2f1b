//! The 3D view's panel: the canvas and its mouse controls, the settings, dropped or picked depth files,
//! and the numbers table. Once the renderer is up, an `AnimationLoop` runs `ViewLoop` until the panel is
//! unmounted.

use std::cell::RefCell;
use std::rc::Rc;

use leptos::prelude::*;
use wasm_bindgen::JsCast;

use super::animation_loop::AnimationLoop;
use super::depth_files::DepthFiles;
use super::feed::CloudFeed;
use super::file_drop::{files_of, read_into};
use super::renderer::{ColorBy, Renderer};
use super::stats::{CloudSource, CloudStats};
use super::view_loop::{Controls, ViewLoop};
use super::view_state::ViewState;
use crate::clock::now_ms;
use crate::lab::Lab;
use crate::live::TofView;

/// The view once its renderer is up: its state, shared with the mouse handlers, and the loop drawing
/// it, which stops when this is dropped (with the panel).
struct RunningView {
    state: Rc<RefCell<ViewState>>,
    _frames: AnimationLoop,
}

/// What became of the last dropped or picked files, shown beside the file picker.
#[derive(Debug, Clone, PartialEq)]
struct DropNote {
    /// Every file was taken.
    ok: bool,
    text: String,
}

#[component]
pub fn CloudPanel(
    feed: StoredValue<Rc<RefCell<CloudFeed>>, LocalStorage>,
    stats: RwSignal<CloudStats>,
    tof: RwSignal<TofView>,
    lab: RwSignal<Lab>,
) -> impl IntoView {
    let feed = feed.get_value();
    let feed_for_files = feed.clone();
    let canvas_ref = NodeRef::<leptos::html::Canvas>::new();
    let point_size = RwSignal::new(2.0f32);
    let color_by = RwSignal::new(ColorBy::Rgb);
    let live = RwSignal::new(false);
    let stride = RwSignal::new(super::feed::DEFAULT_STRIDE);
    let grid = RwSignal::new(true);
    let board = RwSignal::new(true);
    let controls = Controls {
        point_size,
        color_by,
        live,
        stride,
        grid,
        board,
        tof,
        lab,
    };
    let running = StoredValue::new_local(None::<RunningView>);
    Effect::new(move |started: Option<bool>| {
        if started == Some(true) {
            return true;
        }
        let Some(canvas) = canvas_ref.get() else {
            return false;
        };
        let feed = feed.clone();
        wasm_bindgen_futures::spawn_local(async move {
            canvas.set_width(canvas.client_width().max(1) as u32);
            canvas.set_height(canvas.client_height().max(1) as u32);
            match Renderer::new(canvas.clone()).await {
                Ok(renderer) => {
                    stats.update(|s| s.backend = Some(renderer.backend));
                    let state = Rc::new(RefCell::new(ViewState::new(renderer)));
                    let mut view_loop = ViewLoop::new(state.clone(), feed, stats, controls, canvas);
                    let frames = AnimationLoop::start(move || view_loop.frame());
                    // Unmounted meanwhile: the value comes back and is dropped, which stops the loop.
                    let _ = running.try_set_value(Some(RunningView {
                        state,
                        _frames: frames,
                    }));
                }
                Err(problem) => stats.update(|s| s.problem = Some(problem)),
            }
        });
        true
    });
    // Dropped (or picked) depth files: gathered across drops, built into the view's cloud.
    let dropped = Rc::new(RefCell::new(DepthFiles::default()));
    let drop_note = RwSignal::new(None::<DropNote>);
    let load = move |files: Vec<web_sys::File>| {
        let (dropped, feed) = (dropped.clone(), feed_for_files.clone());
        wasm_bindgen_futures::spawn_local(async move {
            let mut gathered = dropped.borrow().clone();
            let problems = read_into(files, &mut gathered).await;
            let started = now_ms();
            let built = {
                let mut feed = feed.borrow_mut();
                let built = gathered.build(stride.get_untracked(), &mut feed.cloud);
                if let Ok(Some(_)) = built {
                    feed.fresh = true;
                    feed.reframe = true;
                    feed.build_ms = now_ms() - started;
                    feed.captured_ms = started;
                }
                built
            };
            let note = match built {
                Ok(Some(what)) => {
                    live.set(false);
                    stats.update(|s| s.source = CloudSource::Depth);
                    DropNote {
                        ok: problems.is_empty(),
                        text: [vec![what], problems].concat().join("; "),
                    }
                }
                Ok(None) => DropNote {
                    ok: problems.is_empty(),
                    text: [problems, vec![gathered.missing().unwrap_or_default().to_owned()]]
                        .concat()
                        .join("; "),
                },
                Err(problem) => DropNote {
                    ok: false,
                    text: [problems, vec![problem]].concat().join("; "),
                },
            };
            drop_note.set(Some(note));
            *dropped.borrow_mut() = gathered;
        });
    };
    let load_picked = load.clone();
    let with_view = move |f: &dyn Fn(&mut ViewState)| {
        let _ = running.try_with_value(|running| {
            if let Some(running) = running {
                f(&mut running.state.borrow_mut());
            }
        });
    };
    view! {
        <div class="cloud-wrap"
            on:dragover=move |e: leptos::ev::DragEvent| e.prevent_default()
            on:drop=move |e: leptos::ev::DragEvent| {
                e.prevent_default();
                load(files_of(e.data_transfer().and_then(|d| d.files())));
            }>
            <canvas node_ref=canvas_ref class="cloud" title="drag: orbit, shift-drag: pan, wheel: zoom"
                on:mousedown=move |e: leptos::ev::MouseEvent| with_view(&|v| v.start_drag(f64::from(e.client_x()), f64::from(e.client_y()), e.shift_key()))
                on:mousemove=move |e: leptos::ev::MouseEvent| with_view(&|v| v.drag_to(f64::from(e.client_x()), f64::from(e.client_y())))
                on:mouseup=move |_| with_view(&ViewState::end_drag)
                on:wheel=move |e: leptos::ev::WheelEvent| {
                    e.prevent_default();
                    with_view(&|v| v.zoom(e.delta_y()));
                }></canvas>
        </div>
        <div class="controls">
            <button class="live" on:click=move |_| {
                live.update(|l| *l = !*l);
                stats.update(|s| s.source = CloudSource::Pseudo);
            }>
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
            <label><input type="checkbox" prop:checked=grid on:change=move |_| grid.update(|g| *g = !*g) />" grid, axes"</label>
            <label><input type="checkbox" prop:checked=board on:change=move |_| board.update(|b| *b = !*b) />" TOF board"</label>
        </div>
        <p class="drop">
            <label>"depth files (or drop them on the view): "
                <input type="file" class="depth-files" multiple accept=".png,.json,.jpg,.jpeg"
                    on:change=move |e: leptos::ev::Event| {
                        let input = e.target().and_then(|t| t.dyn_into::<web_sys::HtmlInputElement>().ok());
                        load_picked(files_of(input.and_then(|i| i.files())));
                    } />
            </label>
            {move || drop_note.get().map(|note| view! { <span class="flag" class:bad=!note.ok>{note.text}</span> })}
        </p>
        <table class="values stats">
            <tr><th>"source"</th><td data-field="source">{move || stats.with(|s| s.source.describe())}</td>
                <th></th><td></td></tr>
            <tr><th>"backend"</th><td data-field="backend">{move || stats.with(|s| s.backend.unwrap_or("starting…"))}</td>
                <th>"points"</th><td>{move || stats.with(|s| s.points.to_string())}</td></tr>
            <tr><th>"cloud build"</th><td>{move || stats.with(|s| format!("{:.1} ms", s.build_ms))}</td>
                <th>"render"</th><td>{move || stats.with(|s| format!("{:.1} ms", s.render_ms))}</td></tr>
            <tr><th>"FPS"</th><td>{move || stats.with(|s| format!("{:.0}", s.fps))}</td>
                <th>"refresh delay"</th><td>{move || stats.with(|s| format!("{:.0} ms", s.refresh_delay_ms))}</td></tr>
        </table>
        <p class="note">"Axes: x red, y green, z blue (camera frame, y down). The TOF board: emitter triangle \
            (yellow) at the camera, receiver triangle (cyan) and its axes at the pose the bridge sends."</p>
        <p class="note">"Live pseudo-depth (seed 004): the camera frame's gray level as depth, fx = fy = 500 — a \
            picture of brightness, not a distance. Off until started: on a software GPU drawing it slows the camera."</p>
        {move || stats.with(|s| s.problem.clone()).map(|p| view! { <p class="flag bad">{p}</p> })}
    }
}
