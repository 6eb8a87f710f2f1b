// Many cells in the page: two simulated bridges (cells a and b, different scenarios) publish over Zenoh
// to a hub; the page opened on the hub lists both cells, shows one, switches to the other on a pick
// (the sonar readout follows that cell's simulator), and marks a stopped cell offline.
import { test } from "node:test";
import assert from "node:assert/strict";
import { createServer } from "node:net";
import { startBridge, openPage, waitFor } from "./harness.mjs";

const freePort = () => new Promise((resolve) => {
  const server = createServer().listen(0, "127.0.0.1", () => {
    const { port } = server.address();
    server.close(() => resolve(port));
  });
});

test("a hub's page picks between cells and shows a stopped one offline", async () => {
  const endpoint = `tcp/127.0.0.1:${await freePort()}`;
  const hub = await startBridge(["--zenoh-listen", endpoint], { subcommand: "hub" });
  const cell = (name, scenario) =>
    startBridge(["--simulate", "--scenario", scenario, "--zenoh", "--cell", name, "--zenoh-connect", endpoint]);
  // a: the object stays at 0.5 m; b: the sweep from 0.1 m to 1.0 m.
  const a = await cell("a", "static");
  const b = await cell("b", "sweep");
  const { browser, page, errors } = await openPage(hub.url);
  try {
    await waitFor(page, () => window.cobotsense?.state().sensors.cells.filter((c) => c.online).length === 2);
    const state = () => page.evaluate(() => window.cobotsense.state());
    assert.match(await page.locator(".connection .detail").textContent(), /ZENOH HUB/);
    const picker = page.locator(".cell-picker select");
    assert.deepEqual(await picker.locator("option").evaluateAll((o) => o.map((x) => x.value)), ["a", "b"]);
    // The first online cell is shown: a, whose object stays at 0.5 m.
    await waitFor(page, () => window.cobotsense.state().sensors.hcsr04?.cell === "a");
    let sonar = (await state()).sensors;
    assert.equal(sonar.cell, "a");
    assert.equal(sonar.hcsr04.truth.D_m, 0.5);
    // Pick b: the readout is b's (its sweep), never a's again.
    await picker.selectOption("b");
    await waitFor(page, () => window.cobotsense.state().sensors.hcsr04?.cell === "b");
    await waitFor(page, () => window.cobotsense.state().sensors.hcsr04.truth.D_m !== 0.5);
    sonar = (await state()).sensors;
    assert.equal(sonar.cell, "b");
    // Stop b: the picker says so and the safety view fails safe on the stale input.
    await b.stop();
    await waitFor(page, () => window.cobotsense.state().sensors.cells.find((c) => c.name === "b")?.online === false, undefined, 20_000);
    assert.match(await page.locator(".cell-picker").textContent(), /cell b is offline/);
    await waitFor(page, () => window.cobotsense.state().safety.zone === "protective_stop", undefined, 10_000);
    await page.screenshot({ path: "artifacts/cells.png", fullPage: false });
    assert.deepEqual(errors, []);
  } catch (error) {
    // The hub's log says when it saw each cell's token come and go: the first thing to read on a failure.
    error.message += `\nhub log:\n${hub.stderr().split("\n").slice(-40).join("\n")}`;
    throw error;
  } finally {
    await browser.close();
    await a.stop();
    await b.stop();
    await hub.stop();
  }
});
