// Live sensor data from the bridge's simulator reaches the page: the sonar and TOF panels show values
// close to the simulator's ground truth at the boards' rates, and the scenario picker drives the simulator.
import { test } from "node:test";
import assert from "node:assert/strict";
import { startBridge, openPage, waitFor } from "./harness.mjs";

test("simulated sonar and TOF samples are shown live and match the ground truth", async () => {
  const bridge = await startBridge(["--simulate", "--seed", "7"]);
  const { browser, page, errors } = await openPage(bridge.url);
  try {
    await waitFor(page, () => window.cobotsense?.state().sonar.samples >= 40 && window.cobotsense.state().tof.samples >= 150, undefined, 20_000);
    const state = await page.evaluate(() => window.cobotsense.state());
    assert.equal(state.bridge.source, "simulator");
    assert.ok(state.sonar.rate_hz > 12 && state.sonar.rate_hz < 20, `sonar ${state.sonar.rate_hz} Hz`);
    assert.ok(state.tof.rate_hz > 45 && state.tof.rate_hz < 75, `tof ${state.tof.rate_hz} Hz`);
    const tof = state.tof.latest;
    assert.ok(tof.valid, tof.problem);
    assert.ok(Math.abs(tof.xyz_mm[2] - tof.truth.xyz_mm[2]) < 5, `z ${tof.xyz_mm[2]} vs ${tof.truth.xyz_mm[2]}`);
    const shown = await page.locator('#sonar [data-field="D"]').textContent();
    const metres = parseFloat(shown);
    assert.ok(Math.abs(metres - 0.5) < 0.02, `panel shows ${shown}`);
    assert.match(await page.locator(".connection .detail").textContent(), /SIMULATED sensors/);
    await page.screenshot({ path: "artifacts/live_sensors.png", fullPage: true });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    bridge.stop();
  }
});

test("the scenario picker switches the simulator (sweep starts at 10 cm)", async () => {
  const bridge = await startBridge(["--simulate"]);
  const { browser, page, errors } = await openPage(bridge.url);
  try {
    await page.locator(".scenario select").waitFor({ timeout: 20_000 });
    await page.locator(".scenario select").selectOption("sweep");
    await waitFor(page, () => {
      const latest = window.cobotsense.state().sonar.latest;
      return latest && Math.abs(latest.truth.D_m - 0.1) < 1e-9;
    }, undefined, 20_000);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    bridge.stop();
  }
});
