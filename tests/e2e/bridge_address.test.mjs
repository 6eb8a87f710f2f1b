// The page can read another bridge than the one serving it: typing its address switches the link (the
// other bridge must allow this page's origin), and a bad address is refused with a message.
import { test } from "node:test";
import assert from "node:assert/strict";
import { startBridge, openPage } from "./harness.mjs";

test("an entered bridge address switches the page to that bridge", async () => {
  const home = await startBridge(["--simulate", "--seed", "1"]);
  const origin = home.url.replace(/\/$/, "");
  const other = await startBridge(["--simulate", "--seed", "2", "--allow-origin", origin]);
  const { browser, page, errors } = await openPage(home.url);
  try {
    await page.waitForFunction(() => window.cobotsense?.state().bridge.state === "connected", null, { timeout: 20_000 });
    const first = (await page.evaluate(() => window.cobotsense.state())).bridge.session_id;
    const input = page.locator(".bridge-address input");
    await input.fill("ftp://nowhere");
    await page.locator(".bridge-address button").click();
    assert.match(await page.locator(".bridge-address .bad").textContent(), /ftp/);
    await input.fill(other.url.replace("http://", ""));
    await page.locator(".bridge-address button").click();
    await page.waitForFunction((before) => {
      const bridge = window.cobotsense.state().bridge;
      return bridge.state === "connected" && bridge.session_id !== before;
    }, first, { timeout: 20_000 });
    await page.waitForFunction(() => window.cobotsense.state().sonar.samples > 5, null, { timeout: 20_000 });
    // Back to the page's own bridge with an empty address.
    await input.fill("");
    await page.locator(".bridge-address button").click();
    await page.waitForFunction((before) => window.cobotsense.state().bridge.session_id === before, first, { timeout: 20_000 });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    home.stop();
    other.stop();
  }
});
