// The point cloud view on both backends: wgpu picks WebGPU in Chromium with the SwiftShader flags and WebGL2
// without them (the backend is shown),
// the live pseudo-depth cloud of the demo video is built and drawn once started, and the canvas shows it
// (not a blank clear colour).
import { test } from "node:test";
import assert from "node:assert/strict";
import { startBridge, openPage, CHROMIUM_ARGS } from "./harness.mjs";

// Without the WebGPU flags Chromium has no WebGPU adapter and wgpu falls back to WebGL2.
const WEBGL_ONLY = CHROMIUM_ARGS.filter((a) => !/webgpu|Vulkan|use-vulkan/.test(a));

/** Pixels of a PNG screenshot within `tolerance` (sum of |difference|) of `rgb`, decoded in the page. */
async function pixelsNear(page, shot, rgb, tolerance) {
  return page.evaluate(async ([b64, rgb, tolerance]) => {
    const bitmap = await createImageBitmap(await (await fetch(`data:image/png;base64,${b64}`)).blob());
    const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    const ctx = canvas.getContext("2d");
    ctx.drawImage(bitmap, 0, 0);
    const px = ctx.getImageData(0, 0, bitmap.width, bitmap.height).data;
    let n = 0;
    for (let i = 0; i < px.length; i += 4) {
      if (Math.abs(px[i] - rgb[0]) + Math.abs(px[i + 1] - rgb[1]) + Math.abs(px[i + 2] - rgb[2]) <= tolerance) n++;
    }
    return [n, px.length / 4];
  }, [shot.toString("base64"), rgb, tolerance]);
}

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
    const [background, total] = await pixelsNear(page, shot, [15, 18, 23], 30);
    const drawn = total - background;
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
    await new Promise((r) => setTimeout(r, 300));
    const canvas = page.locator("canvas.cloud");
    const shot = await canvas.screenshot({ path: "artifacts/cloud_scene.png" });
    // The receiver triangle is cyan (90, 220, 230), the emitter triangle yellow (240, 190, 60).
    const [cyan] = await pixelsNear(page, shot, [90, 220, 230], 60);
    const [yellow] = await pixelsNear(page, shot, [240, 190, 60], 60);
    assert.ok(cyan > 20 && yellow > 20, `cyan ${cyan}, yellow ${yellow} pixels`);
    // Switched off, the board goes.
    await page.locator("#cloud label", { hasText: "TOF board" }).locator("input").uncheck();
    await page.waitForFunction(() => !window.cobotsense.state().cloud.tof_drawn, null, { timeout: 5_000 });
    await new Promise((r) => setTimeout(r, 300));
    const [cyanAfter] = await pixelsNear(page, await canvas.screenshot(), [90, 220, 230], 60);
    assert.ok(cyanAfter < cyan / 5, `cyan ${cyanAfter} pixels left`);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    bridge.stop();
  }
});
