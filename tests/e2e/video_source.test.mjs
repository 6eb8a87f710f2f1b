// With no camera (headless Chromium has none), the camera panel plays the bundled demo video and says so.
import { test } from "node:test";
import assert from "node:assert/strict";
import { startBridge, openPage } from "./harness.mjs";

test("without a camera the demo video plays and the page says why", async () => {
  const bridge = await startBridge();
  const { browser, page, errors } = await openPage(bridge.url);
  try {
    await page.waitForFunction(() => window.cobotsense?.state().source === "demo", null, { timeout: 20_000 });
    const text = await page.locator("#camera .source").textContent();
    assert.match(text, /demo video .*no camera/);
    // The video really plays: its clock advances and it has the clip's size.
    await page.waitForFunction(() => document.querySelector("video.feed").currentTime > 0.5, null, { timeout: 20_000 });
    const size = await page.evaluate(() => {
      const video = document.querySelector("video.feed");
      return [video.videoWidth, video.videoHeight];
    });
    assert.deepEqual(size, [640, 480]);
    await page.screenshot({ path: "artifacts/demo_video.png" });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    bridge.stop();
  }
});
