//! The app's components mounted in headless Chromium (`wasm-pack test --headless --chrome web`): the
//! connection badge, and the 3D view's panel with its draw loop.
#![cfg(target_arch = "wasm32")]
#![cfg(test)]

use std::cell::RefCell;
use std::rc::Rc;

use cobotsense_core::ultrasonic::sonar::SonarGeometry;
use cobotsense_web::ConnectionBadge;
use cobotsense_web::cloud_view::feed::CloudFeed;
use cobotsense_web::cloud_view::{CloudPanel, CloudStats};
use cobotsense_web::connection::Connection;
use cobotsense_web::lab::Lab;
use cobotsense_web::live::{Live, TofView};
use leptos::prelude::*;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn badge_attribute_and_text() -> (String, String) {
    let document = web_sys::window().unwrap().document().unwrap();
    let badge = document
        .query_selector(".connection")
        .unwrap()
        .expect("badge is mounted");
    (
        badge.get_attribute("data-state").unwrap_or_default(),
        badge.text_content().unwrap_or_default(),
    )
}

#[wasm_bindgen_test]
fn the_pair_is_drawn_as_the_bridges_hello_describes_it() {
    let live = Live::new();
    assert_eq!(live.sonar_geometry.get_untracked(), SonarGeometry::default());
    let hello = r#"{"type":"hello","version":1,"session_id":"a","bridge_version":"0.1.0","source":"serial","sensors":["hcsr04"],"sonar":{"mode":"bistatic","target":"plane","baseline_m":0.4,"axis_tilt_deg":0.0,"beam_half_angle_deg":15.0,"min_range_m":0.02,"max_range_m":4.0}}"#;
    live.on_text(hello);
    let geometry = live.sonar_geometry.get_untracked();
    assert_eq!((geometry.baseline_m, geometry.axis_tilt_deg), (0.4, 0.0));
    // A hub names no geometry: the default pair again.
    live.on_text(
        r#"{"type":"hello","version":1,"session_id":"b","bridge_version":"0.1.0","source":"hub","sensors":["hcsr04","tof"]}"#,
    );
    assert_eq!(live.sonar_geometry.get_untracked(), SonarGeometry::default());
}

#[wasm_bindgen_test]
async fn connection_badge_follows_the_connection_state() {
    let connection = RwSignal::new(Connection::Connecting { attempt: 2 });
    leptos::mount::mount_to_body(move || view! { <ConnectionBadge connection=connection /> });
    let (state, text) = badge_attribute_and_text();
    assert_eq!(state, "connecting");
    assert!(text.contains("try 2"), "{text}");

    connection.set(Connection::Retrying {
        attempt: 3,
        delay_ms: 2000,
        reason: "bridge went away".into(),
    });
    leptos::task::tick().await;
    let (state, text) = badge_attribute_and_text();
    assert_eq!(state, "disconnected");
    assert!(text.contains("bridge went away; retrying in 2.0 s"), "{text}");
}

/// Resolves after `ms` on the browser's clock (animation frames keep coming meanwhile).
async fn sleep_ms(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        web_sys::window()
            .unwrap()
            .set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms)
            .unwrap();
    });
    wasm_bindgen_futures::JsFuture::from(promise).await.unwrap();
}

/// Waits up to 20 s for `done`.
async fn until(what: &str, done: impl Fn() -> bool) {
    for _ in 0..1000 {
        if done() {
            return;
        }
        sleep_ms(20).await;
    }
    panic!("timed out waiting for {what}");
}

#[wasm_bindgen_test]
async fn the_cloud_panels_loop_draws_the_feeds_cloud_and_stops_when_the_panel_is_unmounted() {
    let now = || web_sys::window().unwrap().performance().unwrap().now();
    // 41 x 41 points on a 0.2 m square, 1 m ahead, waiting in the feed as a camera frame's cloud would.
    let feed = Rc::new(RefCell::new(CloudFeed::default()));
    {
        let mut feed = feed.borrow_mut();
        for i in 0..41 {
            for j in 0..41 {
                let (x, y) = (-0.1 + 0.005 * i as f32, -0.1 + 0.005 * j as f32);
                feed.cloud.positions.push([x, y, 1.0]);
                feed.cloud.colors.push([255, 0, 0]);
            }
        }
        feed.fresh = true;
        feed.captured_ms = now();
    }
    let stats = RwSignal::new(CloudStats::default());
    let (tof, lab) = (RwSignal::new(TofView::default()), RwSignal::new(Lab::default()));
    let document = web_sys::window().unwrap().document().unwrap();
    let for_panel = feed.clone();
    let mounted = leptos::mount::mount_to(document.body().unwrap(), move || {
        let feed = StoredValue::new_local(for_panel);
        view! { <CloudPanel feed=feed stats=stats tof=tof lab=lab /> }
    });
    let canvas: web_sys::HtmlCanvasElement = document
        .query_selector("canvas.cloud")
        .unwrap()
        .expect("the view's canvas is mounted")
        .dyn_into()
        .unwrap();

    // The loop takes the cloud, draws it with the grid and axes, and fits the canvas to its size.
    until("the feed's cloud drawn", || {
        !feed.borrow().fresh && stats.with_untracked(|s| s.refresh_delay_ms > 0.0)
    })
    .await;
    let drawn = stats.get_untracked();
    assert!(drawn.backend.is_some(), "{drawn:?}");
    assert_eq!(drawn.points, 41 * 41, "{drawn:?}");
    assert!(drawn.scene_lines > 3, "{drawn:?}");
    assert_eq!(drawn.problem, None);
    let on_page = (
        canvas.client_width().max(1) as u32,
        canvas.client_height().max(1) as u32,
    );
    assert_eq!((canvas.width(), canvas.height()), on_page);
    // The wheel zooms: the picture is drawn again, so the loop has a frame rate.
    let wheel = js_sys::Function::new_with_args(
        "canvas",
        "canvas.dispatchEvent(new WheelEvent('wheel', { deltaY: -120, bubbles: true, cancelable: true }))",
    );
    wheel.call1(&JsValue::NULL, &canvas).unwrap();
    until("a second picture", || stats.with_untracked(|s| s.fps > 0.0)).await;

    // Unmounted, the panel's loop stops: a new cloud stays untaken, and nothing holds the feed.
    drop(mounted);
    assert!(document.query_selector("canvas.cloud").unwrap().is_none());
    feed.borrow_mut().fresh = true;
    sleep_ms(300).await;
    assert!(
        feed.borrow().fresh,
        "the loop still takes clouds after the panel is gone"
    );
    assert_eq!(Rc::strong_count(&feed), 1);
}
