// The 3D view against three.js (issue 21): the same N points (19 200, 307 200, 2 000 000; the same colours;
// points 3 px wide on screen, no size attenuation; the same view) drawn by the app's renderer (its own
// page wasm: wgpu on WebGPU and on WebGL2) and by three.js `THREE.Points` (npm `three`, a benchmark-only
// package) in one headless Chromium, on SwiftShader here (no GPU). Serves a throw-away folder with the real
// bridge: the built app's pkg/ from dist/, three.js's build/, tests/bench/cloud/. Prints frame time
// (interval between animation frames) median and p95 per renderer and N, and ours/three.js; writes
// tests/artifacts/cloud_view_bench.json.
//
// Run through scripts/bench_cloud_view.sh (it builds and installs what this needs). Extra Chromium flags:
// BENCH_CHROMIUM_ARGS="...".
import { mkdtempSync, mkdirSync, rmSync, symlinkSync, writeFileSync, existsSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { CHROMIUM_ARGS, openPage, startBridge } from "../e2e/harness.mjs";
import { medianAndP95 as stats } from "../e2e/figures.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const dist = process.env.COBOTSENSE_DIST ?? resolve(here, "../../dist");
const threeBuild = join(here, "node_modules/three/build");
for (const needed of [join(dist, "pkg/cobotsense_web.js"), join(threeBuild, "three.module.js")]) {
  if (!existsSync(needed)) throw new Error(`${needed} is missing: run scripts/bench_cloud_view.sh`);
}

const site = mkdtempSync(join(tmpdir(), "cobotsense-cloud-bench-"));
const links = {
  pkg: join(dist, "pkg"),
  three: threeBuild,
  "index.html": join(here, "cloud/index.html"),
  "bench.mjs": join(here, "cloud/bench.mjs"),
};
for (const [name, target] of Object.entries(links)) symlinkSync(target, join(site, name));

const bridge = await startBridge([], { staticDir: site });
const extra = (process.env.BENCH_CHROMIUM_ARGS ?? "").split(" ").filter(Boolean);
const { browser, page, errors } = await openPage(bridge.url, { args: [...CHROMIUM_ARGS, ...extra] });
try {
  await page.waitForFunction(() => window.benchResult, null, { timeout: 1_200_000, polling: 1000 });
  const result = await page.evaluate(() => window.benchResult);
  if (result.error) throw new Error(`benchmark page: ${result.error}\n${errors.join("\n")}`);
  console.log(`${result.user_agent}\n${result.size.join("x")} canvas, points ${result.point_px} px, ${result.warmup} ` +
    "warm-up frames; frame time = interval between animation frames, median (p95) over the frames drawn");
  const cell = (c) => c ? `${c.stats.median.toFixed(1)} (${c.stats.p95.toFixed(1)}) ms, ${c.frame_ms.length} fr` : "-";
  console.log(["points", "ours WebGPU", "ours WebGL2", "three.js WebGL2", "WebGPU/three", "WebGL2/three"].join(" | "));
  for (const c of result.cases) c.stats = stats(c.frame_ms);
  for (const points of [...new Set(result.cases.map((c) => c.points))]) {
    const of = (renderer, backend) => result.cases.find((c) => c.points === points && c.renderer === renderer &&
      c.backend.startsWith(backend));
    const [gpu, gl, three] = [of("ours", "webgpu"), of("ours", "webgl"), of("three.js", "webgl")];
    const ratio = (c) => (c && three ? (c.stats.median / three.stats.median).toFixed(2) : "-");
    console.log([points, cell(gpu), cell(gl), cell(three), ratio(gpu), ratio(gl)].join(" | "));
  }
  mkdirSync(join(here, "../artifacts"), { recursive: true });
  writeFileSync(join(here, "../artifacts/cloud_view_bench.json"), JSON.stringify(result, null, 1));
  if (errors.length) console.log(`page errors:\n${errors.join("\n")}`);
} finally {
  await browser.close();
  bridge.stop();
  rmSync(site, { recursive: true, force: true });
}
