//! The 3D view's panel: canvas, controls, numbers; a requestAnimationFrame loop that uploads a fresh
//! cloud and draws.

use crate::clock::now_ms;
use std::cell::RefCell;
use std::rc::Rc;

use leptos::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use super::depth_files::DepthFiles;
use super::feed::CloudFeed;
use super::file_drop::{files_of, read_into};
use super::orbit::Orbit;
use super::renderer::{ColorBy, Renderer};
use super::scene;
use crate::lab::Lab;
use crate::live::{Rate, TofView};
use cobotsense_core::cloud::pseudo_depth;
use cobotsense_core::vision::{PackedFrame, PixelFormat};

/// Where the view's cloud comes from.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum CloudSource {
    /// The live camera frames' gray level (seed 004).
    #[default]
    Pseudo,
    /// Depth files dropped on the view.
    Depth,
}

impl CloudSource {
    /// The test hook's word.
    pub fn name(self) -> &'static str {
        match self {
            CloudSource::Pseudo => "pseudo",
            CloudSource::Depth => "depth",
        }
    }

    fn describe(self) -> &'static str {
        match self {
            CloudSource::Pseudo => "live pseudo-depth",
            CloudSource::Depth => "depth image",
        }
    }
}

/// What the panel and `window.cobotsense.state().cloud` report.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CloudStats {
    pub source: CloudSource,
    pub points: usize,
    /// "webgpu" | "webgl" once the renderer is up.
    pub backend: Option<&'static str>,
    pub build_ms: f64,
    pub render_ms: f64,
    pub fps: f64,
    /// Frame captured -> its cloud drawn, ms.
    pub refresh_delay_ms: f64,
    pub problem: Option<String>,
    /// Reference line segments drawn (grid, axes, TOF board).
    pub scene_lines: usize,
    /// The TOF board is drawn at a pose from the bridge.
    pub tof_drawn: bool,
}

/// Bounds the grid covers before there is a cloud, m (room for the TOF board ahead of the camera).
const EMPTY_BOUNDS: ([f32; 3], [f32; 3]) = ([-0.5, -0.3, 0.0], [0.5, 0.3, 1.0]);
/// A moving TOF board redraws the view at most this often, ms (a software GPU must keep up with video).
const POSE_REDRAW_MS: f64 = 100.0;

/// What the reference lines are built from; rebuilt when it changes.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SceneInputs {
    bounds: ([f32; 3], [f32; 3]),
    pose: Option<[f64; 16]>,
    grid: bool,
    board: bool,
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
    cloud_bounds: Option<([f32; 3], [f32; 3])>,
    scene: Option<(SceneInputs, f64)>,
    lines: Vec<scene::LineVertex>,
}

impl ViewState {
    /// Rebuilds and uploads the reference lines when their inputs changed (a moving board at most every
    /// `POSE_REDRAW_MS`); true when it did.
    fn refresh_scene(
        &mut self,
        inputs: SceneInputs,
        layout: Option<&cobotsense_core::ultrasonic::tof::Layout>,
        now: f64,
    ) -> bool {
        if let Some((last, at)) = self.scene {
            let only_pose = SceneInputs {
                pose: inputs.pose,
                ..last
            } == inputs;
            if last == inputs || (only_pose && now - at < POSE_REDRAW_MS) {
                return false;
            }
        }
        self.lines.clear();
        if inputs.grid {
            scene::camera_axes(&mut self.lines);
            scene::floor_grid(&mut self.lines, inputs.bounds.0, inputs.bounds.1);
        }
        if let (true, Some(pose), Some(layout)) = (inputs.board, inputs.pose, layout) {
            scene::tof_board(&mut self.lines, layout, &pose);
        }
        let ViewState {
            renderer,
            packed,
            lines,
            ..
        } = self;
        renderer.upload_lines(lines, packed);
        self.scene = Some((inputs, now));
        self.dirty = true;
        true
    }
}

/// A Table 1 run's side of the loop: builds the due frame's cloud from the newest camera frame.
#[derive(Default)]
struct TableOneDriver {
    /// When the run first polled.
    since_ms: Option<f64>,
    /// The arrival time of the frame built and not drawn yet.
    pending: Option<f64>,
    /// The frame drawn in the last callback (arrival, build ms, render ms, points): on screen by the next
    /// callback, which is when it counts as refreshed (the GPU's work and the page's compositing
    /// included, not only the draw call's CPU time).
    drawn: Option<(f64, f64, f64, usize)>,
}

/// A run with no camera frame this long fails with a message instead of waiting for ever, ms.
const NO_FRAME_TIMEOUT_MS: f64 = 5000.0;

impl TableOneDriver {
    fn poll(&mut self, feed: &mut CloudFeed, lab: RwSignal<Lab>, now: f64) {
        let since = *self.since_ms.get_or_insert(now);
        if let Some((arrival, build_ms, render_ms, points)) = self.drawn.take() {
            lab.update(|l| l.cloud_drawn(arrival, now, build_ms, render_ms, points));
        }
        let taken = lab.try_update_untracked(|l| (l.take_cloud_frame(now), l.drives_cloud()));
        let Some((due, still_running)) = taken else {
            return;
        };
        if !still_running {
            lab.notify();
        }
        let Some(arrival) = due else {
            return;
        };
        let (width, height) = feed.frame_size;
        let CloudFeed {
            frame_rgba,
            cloud,
            stride,
            ..
        } = &mut *feed;
        let started = now_ms();
        let built = PackedFrame::new(width, height, PixelFormat::Rgba, frame_rgba)
            .map_err(|e| e.to_string())
            .and_then(|frame| pseudo_depth(&frame, *stride, cloud).map_err(|e| e.to_string()));
        match built {
            Ok(_) => {
                feed.build_ms = now_ms() - started;
                feed.captured_ms = arrival;
                feed.fresh = true;
                self.pending = Some(arrival);
            }
            Err(_) if frame_rgba.is_empty() && now - since < NO_FRAME_TIMEOUT_MS => {}
            Err(why) => lab.update(|l| {
                l.fail(format!(
                    "no camera frames for the 3D view ({why}): start the webcam or the demo video"
                ))
            }),
        }
    }
}

/// The view's settings the loop reads.
#[derive(Clone, Copy)]
struct Controls {
    point_size: RwSignal<f32>,
    color_by: RwSignal<ColorBy>,
    live: RwSignal<bool>,
    stride: RwSignal<usize>,
    grid: RwSignal<bool>,
    board: RwSignal<bool>,
    tof: RwSignal<TofView>,
    /// The experiments; a Table 1 run drives the view.
    lab: RwSignal<Lab>,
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
        grid,
        board,
        tof,
        lab,
    } = controls;
    let mut table_1 = TableOneDriver::default();
    let layout = cobotsense_core::ultrasonic::tof::TofGeometry::default()
        .layout()
        .ok();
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
                let driving = lab.with_untracked(Lab::drives_cloud);
                feed.keep_frame = driving;
                feed.wanted = live.get_untracked() && !driving;
                feed.stride = stride.get_untracked();
                if driving {
                    table_1.poll(&mut feed, lab, now_ms());
                } else {
                    table_1 = TableOneDriver::default();
                }
                if feed.fresh {
                    let ViewState { renderer, packed, .. } = &mut *view;
                    renderer.upload(&feed.cloud, packed);
                    feed.fresh = false;
                    delay = Some(feed.captured_ms);
                    view.dirty = true;
                    if (feed.reframe || !view.framed)
                        && let Some((lo, hi)) = feed.cloud.bounds()
                    {
                        view.orbit = Orbit::framing(lo, hi);
                        view.framed = true;
                        feed.reframe = false;
                    }
                    view.cloud_bounds = feed.cloud.bounds();
                    let (points, build_ms) = (feed.cloud.len(), feed.build_ms);
                    stats.update(|s| {
                        s.points = points;
                        s.build_ms = build_ms;
                    });
                }
            }
            let pose = tof.with_untracked(|v| v.last_valid.as_ref().and_then(|s| s.emitter_from_receiver));
            let inputs = SceneInputs {
                bounds: view.cloud_bounds.unwrap_or(EMPTY_BOUNDS),
                pose,
                grid: grid.get_untracked(),
                board: board.get_untracked(),
            };
            if view.refresh_scene(inputs, layout.as_ref(), now_ms()) {
                let lines = view.lines.len() / 2;
                let drawn = inputs.board && inputs.pose.is_some() && layout.is_some();
                stats.update(|s| {
                    s.scene_lines = lines;
                    s.tof_drawn = drawn;
                });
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
            if let Some(arrival) = table_1.pending.take() {
                let (build_ms, points) = feed.borrow().build_ms_and_points();
                table_1.drawn = Some((arrival, build_ms, finished - started, points));
            }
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
                        cloud_bounds: None,
                        scene: None,
                        lines: Vec::new(),
                    }));
                    *slot.borrow_mut() = Some(state.clone());
                    run_loop(state, feed, stats, controls, canvas);
                }
                Err(problem) => stats.update(|s| s.problem = Some(problem)),
            }
        });
        true
    });
    // Dropped (or picked) depth files: gathered across drops, built into the view's cloud.
    let dropped = Rc::new(RefCell::new(DepthFiles::default()));
    let drop_note = RwSignal::new(None::<(bool, String)>);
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
                    (problems.is_empty(), [vec![what], problems].concat().join("; "))
                }
                Ok(None) => (
                    problems.is_empty(),
                    [problems, vec![gathered.missing().unwrap_or_default().to_owned()]]
                        .concat()
                        .join("; "),
                ),
                Err(problem) => (false, [problems, vec![problem]].concat().join("; ")),
            };
            drop_note.set(Some(note));
            *dropped.borrow_mut() = gathered;
        });
    };
    let load_picked = load.clone();
    let with_view = move |f: &dyn Fn(&mut ViewState)| {
        if let Some(state) = view_state.borrow().as_ref() {
            f(&mut state.borrow_mut());
        }
    };
    let (down, moved, up, wheel) = (with_view.clone(), with_view.clone(), with_view.clone(), with_view);
    view! {
        <div class="cloud-wrap"
            on:dragover=move |e: leptos::ev::DragEvent| e.prevent_default()
            on:drop=move |e: leptos::ev::DragEvent| {
                e.prevent_default();
                load(files_of(e.data_transfer().and_then(|d| d.files())));
            }>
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
            {move || drop_note.get().map(|(ok, note)| view! { <span class="flag" class:bad=!ok>{note}</span> })}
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
