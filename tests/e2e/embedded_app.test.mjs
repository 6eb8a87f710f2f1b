// One binary: the bridge started from an empty folder with no --static serves the app built into it
// (precompressed, revalidated by ETag on reload) and the models from --models; the page's person
// detector gets ready and the fake camera's walker is tracked; the times from opening the page are written
// to artifacts/page_start.json (BENCHMARKS.md, "page start").
import { test } from "node:test";
import assert from "node:assert/strict";
import { mkdtempSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { startBridge, openPage, fakeCameraArgs, testdata } from "./harness.mjs";

const MODELS = join(resolve(process.env.COBOTSENSE_DIST ?? "../dist"), "models");

test("the app built into the binary is served from any folder, precompressed and revalidated", async () => {
  const empty = mkdtempSync(join(tmpdir(), "cobotsense-embedded-"));
  const bridge = await startBridge(["--simulate", "--models", MODELS], { staticDir: null, cwd: empty });
  const { browser, page, errors } = await openPage("about:blank", {
    args: fakeCameraArgs(testdata("video/vtest_f030-129_640x480.y4m")),
  });
  try {
    const opened = Date.now();
    await page.goto(bridge.url);
    await page.waitForFunction(() => window.cobotsense?.state().models?.person?.state === "ready", null,
      { timeout: 60_000, polling: 50 });
    const personReadyMs = Date.now() - opened;
    const models = (await page.evaluate(() => window.cobotsense.state())).models;
    // The clip has people in view from its first frame: the first track after opening the page.
    await page.waitForFunction(() => {
      const s = window.cobotsense.state();
      return s.track && !s.track.lost;
    }, null, { timeout: 60_000, polling: 50 });
    const firstTrackMs = Date.now() - opened;
    await page.waitForFunction(() => {
      const m = window.cobotsense.state().models;
      return ["person", "classify", "objects"].every((role) => m[role]?.state === "ready");
    }, null, { timeout: 90_000, polling: 50 });
    const allReadyMs = Date.now() - opened;

    // The worker's wasm comes brotli-compressed from the binary, with an ETag; asked again with that
    // ETag (a reload), it is 304 Not Modified. The models (files) revalidate by Last-Modified.
    const wasmUrl = new URL("pkg/cobotsense_worker_bg.wasm", bridge.url);
    const wasm = await fetch(wasmUrl, { headers: { "accept-encoding": "gzip, deflate, br" } });
    assert.equal(wasm.status, 200);
    assert.equal(wasm.headers.get("content-encoding"), "br");
    assert.equal(wasm.headers.get("content-type"), "application/wasm");
    assert.equal(wasm.headers.get("cache-control"), "no-cache");
    const etag = wasm.headers.get("etag");
    assert.match(etag, /^"[0-9a-f]{16}-br"$/);
    await wasm.arrayBuffer();
    const again = await fetch(wasmUrl, { headers: { "accept-encoding": "br", "if-none-match": etag } });
    assert.equal(again.status, 304);
    const plain = await fetch(wasmUrl, { headers: { "accept-encoding": "identity" } });
    assert.equal(plain.headers.get("content-encoding"), null);
    assert.notEqual(plain.headers.get("etag"), etag);
    const model = await fetch(new URL("models/person_ssdlite_mbv2.onnx", bridge.url));
    assert.equal(model.status, 200);
    const lastModified = model.headers.get("last-modified");
    assert.ok(lastModified);
    await model.arrayBuffer();
    const modelAgain = await fetch(new URL("models/person_ssdlite_mbv2.onnx", bridge.url),
      { headers: { "if-modified-since": lastModified } });
    assert.equal(modelAgain.status, 304);

    // And the page reloads with everything revalidated, the detector ready again.
    await page.reload();
    await page.waitForFunction(() => window.cobotsense?.state().models?.person?.state === "ready", null,
      { timeout: 60_000, polling: 50 });

    writeFileSync("artifacts/page_start.json", JSON.stringify({
      person_ready_ms: personReadyMs, first_track_ms: firstTrackMs, all_models_ready_ms: allReadyMs, models,
    }, null, 1));
    console.log(`page start: person detector ready ${personReadyMs} ms after opening, first track ${firstTrackMs} ms, ` +
      `all three models ${allReadyMs} ms`);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    await bridge.stop();
  }
});
