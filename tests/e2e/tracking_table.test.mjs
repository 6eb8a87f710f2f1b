// Seed 002 Table 1 in the page: Chromium's fake webcam plays the reference clip (vtest frames 30-129,
// people walking, forward then back); the experiments panel measures the live CAMShift track (started and
// restarted by the person detector) in 5 runs of 6 s and reports, per run, the tracker's ms per frame, the FPS
// it allows, the window and the accuracy (each of the detector's answers against the track of the frame it saw),
// with the seed's columns.
import { test } from "node:test";
import assert from "node:assert/strict";
import { rmSync } from "node:fs";
import { startBridge, openPage, waitFor, fakeCameraArgs, forwardThenBackY4m, testdata } from "./harness.mjs";

// Forward then back (198 frames, about 20 s at 10 fps): the fake webcam's loop then moves nobody at once (a
// jump costs the run it falls in the frames until the detector's next answer, and says nothing of the tracker).
const CLIP = forwardThenBackY4m(testdata("video/vtest_f030-129_640x480.y4m"));

test("Table 1 of seed 002: the live track in 5 runs, ms per frame, FPS, window and accuracy", async () => {
  const bridge = await startBridge(["--simulate"]);
  const { browser, page, errors } = await openPage(bridge.url, { args: fakeCameraArgs(CLIP) });
  try {
    await waitFor(page, () => {
      const s = window.cobotsense?.state();
      return s && s.source === "camera" && s.track && !s.track.lost;
    }, undefined, 90_000);
    await page.locator("#experiments select").selectOption("tracking-table");
    await page.locator("#experiments button.run").click();
    await waitFor(page, () => window.cobotsense.state().experiment.phase === "running", undefined, 5_000);
    await waitFor(page, () => ["done", "failed"].includes(window.cobotsense.state().experiment.phase), undefined, 60_000);
    const experiment = (await page.evaluate(() => window.cobotsense.state())).experiment;
    assert.equal(experiment.phase, "done", experiment.summary);
    console.log(experiment.csv);
    console.log(experiment.summary);
    const [header, ...rows] = experiment.csv.trim().split("\n").map((line) => line.split(","));
    assert.deepEqual(header, ["run", "frames", "ms_per_frame", "fps", "window_w_px", "window_h_px", "accuracy_pct"]);
    // A person is in view throughout: the track runs in every one of the 5 runs.
    assert.deepEqual(rows.map((r) => Number(r[0])), [1, 2, 3, 4, 5]);
    const accuracies = [];
    for (const row of rows) {
      const [, frames, ms, fps, w, h] = row.map(Number);
      const line = row.join(",");
      // 6 s of a 10 fps clip (the fake camera repeats frames up to the page's rate).
      assert.ok(frames >= 30, line);
      assert.ok(ms > 0 && ms < 100, line);
      // FPS = 1000 / ms as in the seed (within the CSV's rounding of ms to 3 decimals).
      assert.ok(Math.abs(fps - 1000 / ms) <= 0.05 + 1000 * 0.0005 / (ms * ms), line);
      assert.ok(w > 0 && h > 0 && w <= 640 && h <= 480, line);
      // The detector saw frames in every run (it looks whenever the worker is free during the runs).
      assert.notEqual(row[6], "", line);
      const accuracy = Number(row[6]);
      assert.ok(accuracy >= 50 && accuracy <= 100, line);
      accuracies.push(accuracy);
    }
    // Each answer of the detector checks the track of the frame it saw, as the CLI does per frame (99-100 %
    // on this clip, bridge/tests/tracking_table.rs): 92-100 % per run here, also with both cores loaded
    // (7-98 % when checked against the detector's latest boxes; 47-94 % on a loaded machine with the clip
    // jumping back to its start every 10 s).
    const mean = accuracies.reduce((a, b) => a + b, 0) / accuracies.length;
    assert.ok(mean >= 80, experiment.csv);
    assert.match(experiment.summary, /^tracking-table: 5 runs, \d+ frames: \d+\.\d\d-\d+\.\d\d ms per frame/);
    await page.locator("#experiments .chart svg").waitFor();
    await page.screenshot({ path: "artifacts/tracking-table.png", fullPage: true });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    await bridge.stop();
    rmSync(CLIP);
  }
});
