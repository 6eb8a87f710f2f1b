// The camera path end to end: Chromium's fake webcam plays the reference clip (vtest frames 30-129,
// 640x480, 10 fps, looping); the worker loads the three models, the person detector starts the CAMShift
// track, and the track box overlaps a person (cv2's reference track for that frame, or one of the
// detector's people where they can be now: a detection up to 2.5 s old (the page re-detects every 2 s), its
// box grown by the 5 px a walker in this clip covers per frame since, at most 60 px) on at least 90% of the
// frames. The overlay is really drawn, and the page's own
// numbers (main-thread ms per frame, FPS, frame-to-overlay latency) are written to artifacts/.
// Frames come as WebCodecs video frames copied in their own I420 layout. A second test serves the app
// without its models and without WebCodecs: the page says what to do, frames come through the canvas,
// and a box dragged by hand still starts a track.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync, writeFileSync, mkdtempSync, readdirSync, symlinkSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { startBridge, openPage, fakeCameraArgs, testdata } from "./harness.mjs";
import { median, PersonAnswers } from "./figures.mjs";

const CLIP = testdata("video/vtest_f030-129_640x480.y4m");
const REFERENCE = readFileSync(testdata("camshift/vtest_f030_camshift_cv4.csv"), "utf8")
  .trim().split("\n").slice(1).map((line) => line.split(",").map(Number));

const summary = (values) => ({
  median: median(values),
  max: Math.max(...values),
  answers: values.length,
  each: values.map((ms) => Math.round(ms)),
});
const overlaps = (a, b) => a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
/** How far a person of the clip walks, at most, px per second (the reference track: 3-5 px a frame at 10 fps). */
const WALK_PX_PER_S = 50;
/** Detections older than this do not count (the page re-detects every 2 s; a detection takes ~0.1-0.3 s). */
const DETECTION_MAX_AGE_S = 2.5;
/** The most a detection's box is grown by. */
const DETECTION_MAX_GROW_PX = 60;

test("the fake camera's person is detected and tracked on >= 90% of frames", async () => {
  const bridge = await startBridge(["--simulate"]);
  const { browser, page, errors } = await openPage(bridge.url, { args: fakeCameraArgs(CLIP) });
  try {
    await page.waitForFunction(() => window.cobotsense?.state().source === "camera", null, { timeout: 20_000 });
    await page.waitForFunction(() => {
      const s = window.cobotsense.state();
      return s.track && !s.track.lost && s.labels.length === 3;
    }, null, { timeout: 90_000, polling: 200 });
    // Sample the live state for 12 s (1.2 loops of the clip).
    const samples = [];
    const until = Date.now() + 12_000;
    let lastFrame = -1;
    // Each person detection's frame-sent -> boxes-back and wanted -> boxes-back times.
    const answers = new PersonAnswers();
    const started = { at: Date.now(), runs: (await page.evaluate(() => window.cobotsense.state())).model_runs };
    while (Date.now() < until) {
      const s = await page.evaluate(() => window.cobotsense.state());
      answers.see(s);
      if (s.frame !== lastFrame && s.media_time !== null) {
        samples.push({ t: s.media_time, track: s.track, people: s.people.map((p) => p.box_xyxy_px) });
        lastFrame = s.frame;
      }
      await new Promise((r) => setTimeout(r, 60));
    }
    assert.ok(samples.length >= 60, `only ${samples.length} frames sampled`);
    // Each list of people the page showed, with the media time it first appeared (a detection's answer).
    const detections = [];
    for (const { t, people } of samples) {
      if (JSON.stringify(people) !== JSON.stringify(detections.at(-1)?.people)) detections.push({ t, people });
    }
    let hits = 0;
    const misses = [];
    for (const { t, track } of samples) {
      const row = REFERENCE[Math.round(t * 10) % 100];
      const reference = [row[6], row[7], row[6] + row[8], row[7] + row[9]];
      const box = track && [track.x, track.y, track.x + track.w, track.y + track.h];
      // Where the detected people can be now: their boxes grown by how far they can have walked.
      const people = detections
        .filter((d) => d.t <= t && t - d.t <= DETECTION_MAX_AGE_S)
        .flatMap((d) => d.people.map(([x0, y0, x1, y1]) => {
          const grow = Math.min(WALK_PX_PER_S * (t - d.t), DETECTION_MAX_GROW_PX);
          return [x0 - grow, y0 - grow, x1 + grow, y1 + grow];
        }));
      if (box && (overlaps(box, reference) || people.some((p) => overlaps(box, p)))) hits++;
      else misses.push({ t, track: track && { ...track }, reference, people });
    }
    const share = hits / samples.length;
    assert.ok(share >= 0.9, `track on a person in ${(share * 100).toFixed(1)}% of ${samples.length} frames; ` +
      `the misses: ${JSON.stringify(misses)}`);

    const state = await page.evaluate(() => window.cobotsense.state());
    // One worker below 4 cores, two from 4 (web/src/camera/workers.rs).
    const cores = await page.evaluate(() => navigator.hardwareConcurrency);
    assert.equal(page.workers().length, cores >= 4 ? 2 : 1, `${cores} cores`);
    const windowS = (Date.now() - started.at) / 1e3;
    const runsPerS = Object.fromEntries(Object.entries(state.model_runs)
      .map(([role, runs]) => [role, (runs - (started.runs[role] ?? 0)) / windowS]));
    assert.equal(state.source, "camera");
    assert.equal(state.capture_path, "video frame (I420)");
    assert.ok(samples.some((s) => s.people.length > 0), "the person detector found someone during the clip");
    assert.ok(state.people.every((p) => p.label === "person" && p.score > 0.5), JSON.stringify(state.people));
    // Top-3 labels: three named classes, probabilities in (0, 1] and best first.
    assert.equal(state.labels.length, 3, JSON.stringify(state.labels));
    assert.ok(state.labels.every((l) => typeof l.label === "string" && l.label.length > 0 && l.prob > 0 && l.prob <= 1),
      JSON.stringify(state.labels));
    assert.ok(state.labels.every((l, i) => i === 0 || state.labels[i - 1].prob >= l.prob), JSON.stringify(state.labels));
    for (const key of ["capture", "backproject", "camshift", "person", "classify", "person_model", "classify_model"]) {
      assert.ok(Number.isFinite(state.timings_ms[key]), `timings_ms.${key}: ${JSON.stringify(state.timings_ms)}`);
    }
    for (const role of ["person", "classify"]) {
      // The model alone is part of its role's time.
      assert.ok(state.timings_ms[`${role}_model`] > 0 && state.timings_ms[`${role}_model`] <= state.timings_ms[role] * 1.05,
        JSON.stringify(state.timings_ms));
    }
    const perf = {
      frames_sampled: samples.length,
      track_on_person_share: share,
      capture_path: state.capture_path,
      main_thread_ms_per_frame: state.timings_ms.main_thread,
      capture_ms: state.timings_ms.capture,
      backproject_ms: state.timings_ms.backproject,
      camshift_ms: state.timings_ms.camshift,
      video_fps: state.fps,
      // Over the whole sampling window (12 s).
      model_runs_per_s: runsPerS,
      model_ms: { person: state.timings_ms.person, classify: state.timings_ms.classify, objects: state.timings_ms.objects },
      model_alone_ms: {
        person: state.timings_ms.person_model, classify: state.timings_ms.classify_model, objects: state.timings_ms.objects_model,
      },
      frame_to_overlay_ms: state.overlay_latency_ms,
      // Frame sent to the person detector -> its boxes back on the page, every answer in the window.
      frame_to_detection_ms: summary(answers.latencies),
      // The first frame a detection was wanted on -> its boxes back (with the wait for a free worker).
      wanted_to_detection_ms: summary(answers.delays),
    };
    writeFileSync("artifacts/camera_perf.json", JSON.stringify(perf, null, 1));
    console.log("camera perf", JSON.stringify(perf));

    // The overlay is drawn: with the video paused, hiding the overlay changes the pixels in the track box.
    await page.evaluate(() => document.querySelector("video.feed").pause());
    await new Promise((r) => setTimeout(r, 300));
    const feed = page.locator("#camera .feed-wrap");
    const withOverlay = await feed.screenshot({ path: "artifacts/camera_tracking.png" });
    await page.evaluate(() => { document.querySelector("canvas.overlay").style.visibility = "hidden"; });
    const without = await feed.screenshot();
    assert.notDeepEqual(withOverlay, without, "the overlay changes what is on screen");
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    bridge.stop();
  }
});

test("with two workers (?workers=2) the three models run and the person is tracked", async () => {
  const bridge = await startBridge(["--simulate"]);
  const { browser, page, errors } = await openPage(`${bridge.url}?workers=2`, { args: fakeCameraArgs(CLIP) });
  try {
    await page.waitForFunction(() => {
      const s = window.cobotsense?.state();
      return s && s.track && !s.track.lost && s.labels.length === 3 && s.model_runs.person > 0 &&
        s.model_runs.classify > 0 && s.model_runs.objects > 0;
    }, null, { timeout: 90_000, polling: 200 });
    const state = await page.evaluate(() => window.cobotsense.state());
    for (const role of ["person", "classify", "objects"]) assert.equal(state.models[role].state, "ready", role);
    assert.equal(state.track.started_by, "detector");
    assert.ok(state.detect_latency_ms > 0 && state.detect_delay_ms >= state.detect_latency_ms - 1, JSON.stringify(state));
    // Two workers, each running worker.js.
    assert.deepEqual(page.workers().map((w) => new URL(w.url()).pathname), ["/worker.js", "/worker.js"]);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    bridge.stop();
  }
});

test("without models the page says what to do, and a box dragged by hand is tracked", async () => {
  // The built app minus its models folder.
  const dist = resolve(process.env.COBOTSENSE_DIST);
  const bare = mkdtempSync(join(tmpdir(), "cobotsense-nomodels-"));
  for (const entry of readdirSync(dist)) {
    if (entry !== "models") symlinkSync(join(dist, entry), join(bare, entry));
  }
  const bridge = await startBridge(["--simulate"], { staticDir: bare });
  // A browser without WebCodecs.
  const init = () => { delete globalThis.VideoFrame; };
  const { browser, page, errors } = await openPage(bridge.url, { args: fakeCameraArgs(CLIP), init });
  try {
    assert.equal(await page.evaluate(() => typeof VideoFrame), "undefined");
    await page.waitForFunction(() => window.cobotsense?.state().models.person.state === "failed", null, { timeout: 30_000 });
    const message = await page.locator('#camera .models li[data-role="person"]').textContent();
    assert.match(message, /person detector failed: .*404.*scripts\/models\.sh.*by hand/);
    await page.waitForFunction(() => window.cobotsense.state().frame > 5, null, { timeout: 20_000 });
    // The camera picker lists the (fake) camera and the resolutions.
    await page.waitForFunction(() => document.querySelectorAll(".camera-picker select")[0]?.options.length >= 2,
      null, { timeout: 10_000 });
    const resolutions = await page.locator(".camera-picker select").nth(1).locator("option").allTextContents();
    assert.deepEqual(resolutions, ["640×480", "320×240", "1280×720"]);
    // Drag a box around the reference person (frame 0: x 512..567, y 199..310) on the scaled canvas.
    const canvas = page.locator("canvas.overlay");
    const box = await canvas.boundingBox();
    const at = (x, y) => [box.x + (x * box.width) / 640, box.y + (y * box.height) / 480];
    await page.mouse.move(...at(512, 199));
    await page.mouse.down();
    await page.mouse.move(...at(540, 250));
    await page.mouse.move(...at(567, 310));
    await page.mouse.up();
    await page.waitForFunction(() => window.cobotsense.state().track?.started_by === "hand", null, { timeout: 10_000 });
    const state = await page.evaluate(() => window.cobotsense.state());
    assert.ok(state.track.w > 0 && state.track.h > 0);
    assert.equal(state.capture_path, "canvas (RGBA)");
    // The only errors are the failed model requests.
    assert.ok(errors.every((e) => /models\/|404|Failed to load resource/.test(e)), errors.join("\n"));
  } finally {
    await browser.close();
    bridge.stop();
  }
});
