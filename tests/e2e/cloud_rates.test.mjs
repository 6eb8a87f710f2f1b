// Seed 004 Table 1 in the page: the experiments panel drives the 3D view with the newest demo-video frame
// at 15-50 FPS and reports, per rate, the refreshes achieved, build and render ms, the refresh delay and
// the classifier's time in the worker (the seed's processing time included it); the numbers hold together
// (never faster than the input, delay at least the processing) and export.
import { test } from "node:test";
import assert from "node:assert/strict";
import { startBridge, openPage, waitFor } from "./harness.mjs";

test("Table 1: the 3D view at 15-50 FPS, achieved rate, processing and delay per rate", async () => {
  const bridge = await startBridge(["--simulate", "--seed", "2"]);
  const { browser, page, errors } = await openPage(bridge.url);
  try {
    await waitFor(page, () => {
      const s = window.cobotsense?.state();
      // The classifier answers (its labels are shown) before the run, so every rate has its time.
      return s && s.frame > 3 && s.cloud.backend !== null && s.labels.length === 3;
    }, undefined, 90_000);
    // How often this browser runs animation frames at all (a software GPU caps the refresh rate).
    const animationHz = await page.evaluate(() => new Promise((resolve) => {
      let n = 0;
      const start = performance.now();
      const tick = () => (performance.now() - start < 1000 ? (n++, requestAnimationFrame(tick)) : resolve(n));
      requestAnimationFrame(tick);
    }));
    console.log(`requestAnimationFrame: ${animationHz} Hz with the camera running`);
    await page.locator("#experiments select").selectOption("cloud-rates");
    await page.locator("#experiments button.run").click();
    await waitFor(page, () => window.cobotsense.state().experiment.phase === "running", undefined, 5_000);
    await waitFor(page, () => ["done", "failed"].includes(window.cobotsense.state().experiment.phase), undefined, 60_000);
    const experiment = (await page.evaluate(() => window.cobotsense.state())).experiment;
    assert.equal(experiment.phase, "done", experiment.summary);
    const [header, ...rows] = experiment.csv.trim().split("\n").map((line) => line.split(","));
    assert.deepEqual(header, ["target_fps", "cloud_fps", "build_ms", "render_ms", "processing_ms", "refresh_delay_ms",
      "points", "classify_ms", "processing_with_classify_ms"]);
    assert.deepEqual(rows.map((r) => Number(r[0])), [15, 20, 25, 30, 35, 40, 50]);
    for (const row of rows) {
      const [target, fps, build, render, processing, delay, points, classify, withClassify] = row.map(Number);
      const line = row.join(",");
      // Never more refreshes than frames arrived (3 s per rate: one frame of slack at the edges).
      assert.ok(fps > 0 && fps <= target + 0.34, line);
      assert.ok(build > 0 && render > 0 && Math.abs(processing - (build + render)) < 0.002, line);
      // A frame is on screen only after it was built and drawn.
      assert.ok(delay >= processing - 0.1, line);
      // The seed's 640x480 frame at every 4th pixel.
      assert.equal(points, 160 * 120, line);
      // Where the classifier ran in the worker during the rate: its mean time, and the view's plus it.
      if (row[7] !== "") {
        assert.ok(classify > 0, line);
        assert.ok(Math.abs(withClassify - (processing + classify)) < 0.002, line);
      } else {
        assert.equal(row[8], "", line);
      }
    }
    // It ran during the run (a loaded machine may starve it for a 3 s rate, not for all seven).
    assert.ok(rows.some((r) => r[7] !== ""), experiment.csv);
    console.log(experiment.csv);
    assert.match(experiment.summary, /^cloud-rates: 7 rates, processing at most \d+\.\d+ ms per frame, \d+\.\d ms with the classifier/);
    await page.locator("#experiments .chart svg").waitFor();
    assert.equal(await page.locator("#experiments .chart svg polyline").count() >= 2, true);
    await page.screenshot({ path: "artifacts/cloud-rates.png", fullPage: true });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    await bridge.stop();
  }
});
