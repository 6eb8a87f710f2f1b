// The sensor link, the safety view and the experiments against a real bridge in --simulate mode:
// the page reports exactly what the bridge sent, the zone follows the simulated step, the view fails
// safe and reconnects when the bridge goes and comes back, and an experiment's CSV matches the
// simulator's truth.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { startBridge, openPage, waitFor } from "./harness.mjs";

const state = (page) => page.evaluate(() => window.cobotsense.state());

test("step 50 -> 100 cm: sensors match the bridge, the zone follows, disconnect fails safe, restart reconnects", async () => {
  let bridge = await startBridge(["--simulate", "--scenario", "step", "--seed", "3"]);
  const listen = new URL(bridge.url).host;
  const { browser, page, errors } = await openPage(bridge.url);
  try {
    // A second client on the same bridge records what it sends, keyed by seq.
    await page.evaluate((url) => {
      window.sent = {};
      const socket = new WebSocket(url.replace("http", "ws") + "ws");
      socket.onmessage = (event) => {
        const message = JSON.parse(event.data);
        if (message.type === "hcsr04") window.sent[message.seq] = message;
      };
    }, bridge.url);
    await waitFor(page, () => window.cobotsense?.state().sensors.hcsr04?.truth?.D_m === 0.5);
    const before = await state(page);
    assert.equal(before.sensors.connected, true);
    assert.ok(before.sensors.rates_hz.hcsr04 > 5, JSON.stringify(before.sensors.rates_hz));
    const shown = before.sensors.hcsr04;
    await waitFor(page, (seq) => window.sent[seq] !== undefined, shown.seq);
    const sent = await page.evaluate((seq) => window.sent[seq], shown.seq);
    for (const key of ["t_ns", "t1_us", "t2_us", "d1_m", "d2_m", "x_m", "y_m", "D_m", "dD_m", "valid"]) {
      if (typeof sent[key] === "number") assert.ok(Math.abs(shown[key] - sent[key]) <= 1e-9 * Math.abs(sent[key]), key);
      else assert.equal(shown[key], sent[key], key);
    }
    // At 0.5 m, standing still: inside the warning distance, decided by the sonar.
    await waitFor(page, () => window.cobotsense.state().safety.zone === "warning");
    let safety = (await state(page)).safety;
    assert.equal(safety.input, "sonar");
    assert.ok(Math.abs(safety.distance_m - 0.5) < 0.03, safety.reason);
    assert.match(safety.reason, /sonar distance 0\.\d{3} ± 0\.\d{3} m is inside the warning distance/);
    // The panel redraws on the UI's next tick, after the state the hook reads: wait for it, then look.
    await waitFor(page, () => /WARNING/.test(document.querySelector("#safety .zone-name")?.textContent ?? ""));
    assert.match(await page.locator("#safety .zone-name").textContent(), /WARNING/);
    // The plot moves: its polyline changes between two looks.
    const plot = page.locator("#sonar svg.timeplot polyline");
    const firstPlot = await plot.getAttribute("points");
    // After the step (5 s in) the object is at 1.0 m: the readout follows and the cell is safe.
    await waitFor(page, () => {
      const s = window.cobotsense.state();
      return s.sensors.hcsr04?.truth?.D_m === 1.0 && s.safety.zone === "safe";
    });
    safety = (await state(page)).safety;
    assert.ok(Math.abs(safety.distance_m - 1.0) < 0.03, safety.reason);
    assert.notEqual(await plot.getAttribute("points"), firstPlot);
    await waitFor(page, () => /warning → safe/.test(document.querySelector("#safety .zone-log")?.textContent ?? ""));
    assert.match(await page.locator("#safety .zone-log").textContent(), /warning → safe/);
    const errorsWhileUp = [...errors];

    // The bridge goes: disconnected, and with no fresh reading the view fails safe.
    await bridge.stop();
    await page.locator('.connection[data-state="disconnected"]').waitFor({ timeout: 15_000 });
    await waitFor(page, () => window.cobotsense.state().safety.zone === "protective_stop", undefined, 5_000);
    assert.match((await state(page)).safety.reason, /no sensor reading/);
    assert.equal((await state(page)).sensors.connected, false);

    // It comes back on the same port: the page reconnects by itself, no reload.
    const framesBefore = await page.evaluate(() => performance.getEntriesByType("navigation").length);
    bridge = await startBridge(["--simulate", "--scenario", "static"], { listen });
    await page.locator('.connection[data-state="connected"]').waitFor({ timeout: 20_000 });
    await waitFor(page, () => window.cobotsense.state().safety.zone === "warning");
    assert.equal(await page.evaluate(() => performance.getEntriesByType("navigation").length), framesBefore);
    assert.deepEqual(errorsWhileUp, []);
  } finally {
    await browser.close();
    await bridge.stop();
  }
});

test("an experiment runs unattended on the simulator and its CSV matches the truth", async () => {
  const bridge = await startBridge(["--simulate", "--seed", "5"]);
  const { browser, page, errors } = await openPage(bridge.url);
  try {
    await page.locator('.connection[data-state="connected"]').waitFor({ timeout: 30_000 });
    await page.locator("#experiments select").selectOption("sonar-accuracy");
    await page.locator("#experiments button.run").click();
    await waitFor(page, () => window.cobotsense.state().experiment.phase === "done", undefined, 60_000);
    const experiment = (await state(page)).experiment;
    assert.equal(experiment.simulated, true);
    const rows = experiment.csv.trim().split("\n").map((line) => line.split(","));
    assert.deepEqual(rows[0], ["true_m", "n", "mean_m", "std_m", "dD_m", "seed_eq3_mean_m"]);
    assert.equal(rows.length, 11);
    let seen = 0;
    for (const [i, row] of rows.slice(1).entries()) {
      assert.ok(Math.abs(Number(row[0]) - (i + 1) / 10) < 1e-9, row.join(","));
      if (row[2] === "") continue;
      seen += 1;
      const [truth, mean, std, error] = [row[0], row[2], row[3], row[4]].map(Number);
      // The simulator's noise: the mean of 10 lies within 3 ΔD of the truth, the spread is mm-sized.
      assert.ok(Math.abs(mean - truth) < 3 * error, row.join(","));
      assert.ok(std < 0.01, row.join(","));
    }
    assert.ok(seen >= 8, `${seen} distances with valid pairs`);
    assert.match(experiment.summary, /^sonar-accuracy: worst \|mean - true\| = \d+\.\d mm/);
    await page.locator("#experiments .chart svg").waitFor();
    // The exports: the CSV as shown, and the plot as SVG and PNG.
    const download = async (label) => {
      const [file] = await Promise.all([
        page.waitForEvent("download"),
        page.locator("#experiments button", { hasText: label }).click(),
      ]);
      return { name: file.suggestedFilename(), bytes: await readFile(await file.path()) };
    };
    const csv = await download("save CSV");
    assert.equal(csv.name, "sonar-accuracy.csv");
    assert.equal(csv.bytes.toString(), experiment.csv);
    const svg = await download("save SVG");
    assert.match(svg.bytes.toString(), /^<svg/);
    const png = await download("save PNG");
    assert.equal(png.name, "sonar-accuracy.png");
    assert.deepEqual([...png.bytes.subarray(1, 4)], [0x50, 0x4e, 0x47]);
    assert.ok(png.bytes.length > 5000, `${png.bytes.length} bytes`);
    await page.screenshot({ path: "artifacts/experiments.png", fullPage: true });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    await bridge.stop();
  }
});
