//! What the 3D view does on each animation frame, one step per job: fit the canvas to its size on the
//! page, note changed settings, steer the camera's feed (building a Table 1 run's due cloud), take a new
//! cloud, refresh the reference lines, and draw when something changed, with the panel's numbers.
//! `AnimationLoop` calls `ViewLoop::frame`.

use std::cell::RefCell;
use std::rc::Rc;

use cobotsense_core::ultrasonic::tof::{Layout, TofGeometry};
use leptos::prelude::*;
use web_sys::HtmlCanvasElement;

use super::feed::CloudFeed;
use super::renderer::ColorBy;
use super::scene_lines::{EMPTY_BOUNDS, SceneInputs};
use super::stats::CloudStats;
use super::table_one::TableOneDriver;
use super::view_state::{DrawSettings, ViewState};
use crate::clock::now_ms;
use crate::lab::Lab;
use crate::live::TofView;

/// The view's settings the loop reads.
#[derive(Clone, Copy)]
pub struct Controls {
    pub point_size: RwSignal<f32>,
    pub color_by: RwSignal<ColorBy>,
    pub live: RwSignal<bool>,
    pub stride: RwSignal<usize>,
    pub grid: RwSignal<bool>,
    pub board: RwSignal<bool>,
    pub tof: RwSignal<TofView>,
    /// The experiments; a Table 1 run drives the view.
    pub lab: RwSignal<Lab>,
}

/// The canvas' size in device pixels, at least 1 x 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct CanvasSize {
    width: u32,
    height: u32,
}

/// The loop's inputs and outputs, and the state it keeps from frame to frame.
pub struct ViewLoop {
    view: Rc<RefCell<ViewState>>,
    feed: Rc<RefCell<CloudFeed>>,
    stats: RwSignal<CloudStats>,
    controls: Controls,
    canvas: HtmlCanvasElement,
    table_1: TableOneDriver,
    /// The TOF board's layout (the default geometry) for drawing it; `None` if it does not solve.
    layout: Option<Layout>,
}

impl ViewLoop {
    pub fn new(
        view: Rc<RefCell<ViewState>>,
        feed: Rc<RefCell<CloudFeed>>,
        stats: RwSignal<CloudStats>,
        controls: Controls,
        canvas: HtmlCanvasElement,
    ) -> Self {
        Self {
            view,
            feed,
            stats,
            controls,
            canvas,
            table_1: TableOneDriver::default(),
            layout: TofGeometry::default().layout().ok(),
        }
    }

    /// One animation frame.
    pub fn frame(&mut self) {
        let view = Rc::clone(&self.view);
        let mut view = view.borrow_mut();
        let size = self.fit_canvas(&mut view);
        self.note_settings(&mut view);
        let captured_ms = {
            let feed = Rc::clone(&self.feed);
            let mut feed = feed.borrow_mut();
            self.steer_feed(&mut feed);
            self.take_cloud(&mut view, &mut feed)
        };
        self.refresh_scene(&mut view);
        if view.dirty {
            self.draw(&mut view, size, captured_ms);
        }
    }

    /// Gives the canvas (and the renderer's surface) as many pixels as it has on the page.
    fn fit_canvas(&self, view: &mut ViewState) -> CanvasSize {
        let size = CanvasSize {
            width: self.canvas.client_width().max(1) as u32,
            height: self.canvas.client_height().max(1) as u32,
        };
        if (self.canvas.width(), self.canvas.height()) != (size.width, size.height) {
            self.canvas.set_width(size.width);
            self.canvas.set_height(size.height);
            view.dirty = true;
        }
        view.renderer.resize(size.width, size.height);
        size
    }

    fn note_settings(&self, view: &mut ViewState) {
        let settings = DrawSettings {
            point_size_px: self.controls.point_size.get_untracked(),
            color_by: self.controls.color_by.get_untracked(),
        };
        if settings != view.last_settings {
            view.last_settings = settings;
            view.dirty = true;
        }
    }

    /// Tells the camera's feed what the view wants (live clouds, or a Table 1 run's frames), and runs
    /// the run's side of the frame.
    fn steer_feed(&mut self, feed: &mut CloudFeed) {
        let lab = self.controls.lab;
        let driving = lab.with_untracked(Lab::drives_cloud);
        feed.keep_frame = driving;
        feed.wanted = self.controls.live.get_untracked() && !driving;
        feed.stride = self.controls.stride.get_untracked();
        if driving {
            self.table_1.poll(feed, lab, now_ms());
        } else {
            self.table_1 = TableOneDriver::default();
        }
    }

    /// Shows the feed's cloud if it is new: when its frame was captured, ms.
    fn take_cloud(&self, view: &mut ViewState, feed: &mut CloudFeed) -> Option<f64> {
        if !feed.fresh {
            return None;
        }
        view.show_cloud(feed);
        feed.fresh = false;
        let (points, build_ms) = (feed.cloud.len(), feed.build_ms);
        self.stats.update(|s| {
            s.points = points;
            s.build_ms = build_ms;
        });
        Some(feed.captured_ms)
    }

    fn refresh_scene(&self, view: &mut ViewState) {
        let pose = self
            .controls
            .tof
            .with_untracked(|v| v.last_valid.as_ref().and_then(|s| s.emitter_from_receiver));
        let inputs = SceneInputs {
            bounds: view.cloud_bounds.unwrap_or(EMPTY_BOUNDS),
            pose,
            grid: self.controls.grid.get_untracked(),
            board: self.controls.board.get_untracked(),
        };
        if let Some(lines) = view.refresh_scene(inputs, self.layout.as_ref(), now_ms()) {
            let drawn = inputs.board && inputs.pose.is_some() && self.layout.is_some();
            self.stats.update(|s| {
                s.scene_lines = lines;
                s.tof_drawn = drawn;
            });
        }
    }

    /// Draws the picture and reports the render time, the FPS and, for a new cloud captured at
    /// `captured_ms`, the refresh delay.
    fn draw(&mut self, view: &mut ViewState, size: CanvasSize, captured_ms: Option<f64>) {
        view.dirty = false;
        let started = now_ms();
        let view_proj = view.orbit.view_proj(size.width as f32 / size.height as f32);
        let DrawSettings {
            point_size_px,
            color_by,
        } = view.last_settings;
        let drawn = view.renderer.render(&view_proj, point_size_px, color_by);
        let finished = now_ms();
        view.rate.tick(finished / 1e3);
        let fps = view.rate.hz();
        self.stats.update(|s| {
            crate::vision_stats::smooth(&mut s.render_ms, finished - started);
            s.fps = fps;
            if let Some(captured) = captured_ms {
                s.refresh_delay_ms = finished - captured;
            }
            s.problem = drawn.err();
        });
        self.table_1.on_drawn(finished - started, &self.feed.borrow());
    }
}
