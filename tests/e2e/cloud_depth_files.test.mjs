// Depth files loaded into the 3D view (the file picker; dropping them does the same): a real RGB-D frame
// gives Open3D's point count, and a synthetic depth image draws its silhouette where it should be.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { deflateSync } from "node:zlib";
import { startBridge, openPage, pixelStats, testdata } from "./harness.mjs";


const CRC_TABLE = Array.from({ length: 256 }, (_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});
const crc32 = (bytes) => {
  let c = 0xffffffff;
  for (const b of bytes) c = CRC_TABLE[(c ^ b) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
};
const chunk = (type, data) => {
  const out = Buffer.alloc(12 + data.length);
  out.writeUInt32BE(data.length, 0);
  out.write(type, 4, "ascii");
  data.copy(out, 8);
  out.writeUInt32BE(crc32(out.subarray(4, 8 + data.length)), 8 + data.length);
  return out;
};
/** A 16-bit grayscale PNG of `width`x`height` with depth(u, v) in mm. */
function depthPng(width, height, depth) {
  const header = Buffer.alloc(13);
  header.writeUInt32BE(width, 0);
  header.writeUInt32BE(height, 4);
  header.set([16, 0, 0, 0, 0], 8);
  const rows = Buffer.alloc(height * (1 + 2 * width));
  for (let v = 0; v < height; v++) {
    for (let u = 0; u < width; u++) rows.writeUInt16BE(depth(u, v), v * (1 + 2 * width) + 1 + 2 * u);
  }
  return Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    chunk("IHDR", header), chunk("IDAT", deflateSync(rows)), chunk("IEND", Buffer.alloc(0)),
  ]);
}

async function openView() {
  const bridge = await startBridge(["--simulate"]);
  const { browser, page, errors } = await openPage(bridge.url);
  await page.waitForFunction(() => window.cobotsense?.state().cloud.backend, null, { timeout: 30_000 });
  return { bridge, browser, page, errors };
}

test("a real RGB-D frame loaded into the view gives Open3D's point count", async () => {
  const { bridge, browser, page, errors } = await openView();
  try {
    const frame = testdata("rgbd/mrpt_openni2_bookshelf");
    const open3d = JSON.parse(readFileSync(testdata("refs/open3d_ref.json"))).mrpt_openni2_bookshelf;
    await page.locator("#cloud select").first().selectOption("1");
    await page.locator("#cloud input.depth-files").setInputFiles(
      ["depth_mm.png", "intrinsics.json", "color.png"].map((name) => `${frame}/${name}`),
    );
    await page.waitForFunction(() => window.cobotsense.state().cloud.source === "depth", null, { timeout: 20_000 });
    await page.waitForFunction(() => window.cobotsense.state().cloud.points > 0, null, { timeout: 20_000 });
    const cloud = (await page.evaluate(() => window.cobotsense.state())).cloud;
    assert.equal(cloud.points, open3d.n_points);
    assert.match(await page.locator("#cloud .drop .flag").textContent(), /273225 points from depth_mm\.png, colours from color\.png/);
    assert.equal(await page.locator('#cloud [data-field="source"]').textContent(), "depth image");
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    bridge.stop();
  }
});

test("a synthetic depth image draws its silhouette in the middle of the view", async () => {
  const { bridge, browser, page, errors } = await openView();
  try {
    // A 1 m plane over the middle half of a 64x48 image, nothing elsewhere.
    const png = depthPng(64, 48, (u, v) => (u >= 16 && u < 48 && v >= 12 && v < 36 ? 1000 : 0));
    const intrinsics = JSON.stringify({ width: 64, height: 48, fx: 64, fy: 64, cx: 32, cy: 24 });
    for (const label of ["grid, axes", "TOF board"]) {
      await page.locator("#cloud label", { hasText: label }).locator("input").uncheck();
    }
    await page.locator("#cloud select").first().selectOption("1");
    await page.locator("#cloud input.depth-files").setInputFiles([
      { name: "plane.png", mimeType: "image/png", buffer: png },
      { name: "plane.json", mimeType: "application/json", buffer: Buffer.from(intrinsics) },
    ]);
    await page.waitForFunction(() => window.cobotsense.state().cloud.points === 32 * 24, null, { timeout: 20_000 });
    // The drawn (non-background) pixels' bounding box; one pixel of border is the canvas's CSS outline.
    // The panel may still be settling its size (a canvas resized but not yet redrawn shows the page's
    // background in the new rows): read it again until two frames 300 ms apart agree, at most 10 s.
    const centred = ({ w, h, x0, y0, x1, y1 }) =>
      Math.abs((x0 + x1) / 2 - w / 2) < 0.03 * w && Math.abs((y0 + y1) / 2 - h / 2) < 0.03 * h;
    let found = null;
    for (let attempt = 0; attempt < 30; attempt += 1) {
      await new Promise((r) => setTimeout(r, 300));
      const shot = await page.locator("canvas.cloud").screenshot({ path: "artifacts/cloud_silhouette.png" });
      const stats = await pixelStats(page, shot, { background: [15, 18, 23], inset: 2 });
      const now = { w: stats.w, h: stats.h, ...stats.drawn };
      const settled = found !== null && JSON.stringify(found) === JSON.stringify(now);
      found = now;
      if (settled && centred(found)) break;
    }
    const { w, h, x0, y0, x1, y1 } = found;
    // Centred (the view frames the cloud), 32 x 24 points keep their 4:3 shape, nothing near the edges.
    assert.ok(centred(found), JSON.stringify(found));
    const aspect = (x1 - x0) / (y1 - y0);
    assert.ok(Math.abs(aspect - 4 / 3) < 0.1, `aspect ${aspect}: ${JSON.stringify(found)}`);
    assert.ok(x0 > 0.1 * w && x1 < 0.9 * w && y0 > 0.1 * h && y1 < 0.9 * h, JSON.stringify(found));
    assert.ok(found.n >= 32 * 24, JSON.stringify(found));
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    bridge.stop();
  }
});
