// The point cloud view on both backends: wgpu picks WebGPU in Chromium with the SwiftShader flags and WebGL2
// without them (the backend is shown),
// the live pseudo-depth cloud of the demo video is built and drawn once started, and the canvas shows it
// (not a blank clear colour).
import { test } from "node:test";
import assert from "node:assert/strict";
import { startBridge, openPage, pixelStats, CHROMIUM_ARGS } from "./harness.mjs";

// Without the WebGPU flags Chromium has no WebGPU adapter and wgpu falls back to WebGL2.
const WEBGL_ONLY = CHROMIUM_ARGS.filter((a) => !/webgpu|Vulkan|use-vulkan/.test(a));

for (const [backend, args] of [["webgpu", CHROMIUM_ARGS], ["webgl", WEBGL_ONLY]]) test(`the live pseudo-depth cloud is drawn with ${backend}`, async () => {
  const bridge = await startBridge(["--simulate"]);
  const { browser, page, errors } = await openPage(bridge.url, { args });
  try {
    await page.waitForFunction(() => window.cobotsense && window.cobotsense.state().cloud.backend, null, { timeout: 30_000 });
    assert.equal((await page.evaluate(() => window.cobotsense.state())).cloud.backend, backend);
    assert.equal(await page.locator('#cloud [data-field="backend"]').textContent(), backend);
    await page.waitForFunction(() => window.cobotsense.state().frame > 3, null, { timeout: 20_000 });
    await page.locator("#cloud button.live").click();
    await page.waitForFunction(() => window.cobotsense.state().cloud.points > 0, null, { timeout: 30_000, polling: 250 });
    const state = await page.evaluate(() => window.cobotsense.state());
    assert.equal(state.cloud.points, 160 * 120, "every 4th pixel of 640x480");
    assert.equal(state.cloud.source, "pseudo");
    assert.ok(state.cloud.build_ms >= 0 && state.cloud.render_ms >= 0);
    await page.locator("#cloud button.live").click();
    await new Promise((r) => setTimeout(r, 500));
    const shot = await page.locator("canvas.cloud").screenshot({ path: `artifacts/cloud_view_${backend}.png` });
    // The clear colour is (15, 18, 23), the points have the video's colours.
    const { drawn: { n: drawn }, total } = await pixelStats(page, shot, { background: [15, 18, 23] });
    assert.ok(drawn > total / 50, `only ${drawn} of ${total} pixels differ from the background`);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    bridge.stop();
  }
});

test("the grid, the axes and the TOF board at the bridge's pose are drawn in the scene", async () => {
  const bridge = await startBridge(["--simulate", "--scenario", "static"]);
  const { browser, page, errors } = await openPage(bridge.url);
  try {
    await page.waitForFunction(() => window.cobotsense?.state().cloud.tof_drawn, null, { timeout: 30_000, polling: 250 });
    const cloud = (await page.evaluate(() => window.cobotsense.state())).cloud;
    // 3 camera axes, grid lines, 6 triangle edges and 3 receiver axes.
    assert.ok(cloud.scene_lines > 12 + 9, `${cloud.scene_lines} lines`);
    // The 48 mm board is small from the default view (~20 px of cyan): zoom in with the wheel, as a user
    // would, so the count does not hang on a few pixels of rasterisation.
    const canvas = page.locator("canvas.cloud");
    await canvas.scrollIntoViewIfNeeded();
    const box = await canvas.boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.wheel(0, -300);
    await new Promise((r) => setTimeout(r, 300));
    const shot = await canvas.screenshot({ path: "artifacts/cloud_scene.png" });
    // The receiver triangle is cyan (90, 220, 230), the emitter triangle yellow (240, 190, 60).
    const board = { colours: [[[90, 220, 230], 60], [[240, 190, 60], 60]] };
    const [cyan, yellow] = (await pixelStats(page, shot, board)).counts;
    assert.ok(cyan > 20 && yellow > 20, `cyan ${cyan}, yellow ${yellow} pixels`);
    // Switched off, the board goes.
    await page.locator("#cloud label", { hasText: "TOF board" }).locator("input").uncheck();
    await page.waitForFunction(() => !window.cobotsense.state().cloud.tof_drawn, null, { timeout: 5_000 });
    await new Promise((r) => setTimeout(r, 300));
    const [cyanAfter] = (await pixelStats(page, await canvas.screenshot(), board)).counts;
    assert.ok(cyanAfter < cyan / 5, `cyan ${cyanAfter} pixels left`);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    bridge.stop();
  }
});
