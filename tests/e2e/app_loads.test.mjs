// The page served by the bridge loads in headless Chromium, the leptos app mounts, shows its main
// panels, connects to the bridge's /ws, and logs no errors.
import { test } from "node:test";
import assert from "node:assert/strict";
import { startBridge, openPage } from "./harness.mjs";

test("the app served by the bridge mounts, shows its panels and connects without errors", async () => {
  const bridge = await startBridge();
  const { browser, page, errors } = await openPage(bridge.url);
  try {
    for (const id of ["camera", "sonar", "safety", "tof", "cloud", "experiments"]) {
      await page.locator(`section.panel#${id} h2`).waitFor({ timeout: 30_000 });
    }
    assert.equal(await page.locator("section.panel").count(), 6);
    await page.locator('.connection[data-state="connected"]').waitFor({ timeout: 15_000 });
    const state = await page.evaluate(() => window.cobotsense.state());
    assert.equal(state.bridge.state, "connected");
    assert.match(state.bridge.session_id, /^[0-9a-f]{16}$/);
    await page.screenshot({ path: "artifacts/app_loads.png", fullPage: true });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    bridge.stop();
  }
});

test("the app shows the bridge going away and schedules a reconnect", async () => {
  const bridge = await startBridge();
  const { browser, page, errors } = await openPage(bridge.url);
  try {
    await page.locator('.connection[data-state="connected"]').waitFor({ timeout: 30_000 });
    // Once the bridge is gone every request to it fails (WebSocket retries, the demo video's range
    // requests): only errors from before count.
    const errorsWhileUp = [...errors];
    bridge.stop();
    await page.locator('.connection[data-state="disconnected"]').waitFor({ timeout: 15_000 });
    const detail = await page.locator(".connection .detail").textContent();
    assert.match(detail, /retrying in \d+\.\d s/);
    assert.deepEqual(errorsWhileUp, []);
  } finally {
    await browser.close();
  }
});
