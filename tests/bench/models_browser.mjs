// Browser benchmark of the three models (issue 4): the app's inference worker (tract-onnx, wasm32 +
// SIMD128) against onnxruntime-web (npm, wasm backend, one thread) on the same ONNX files, in one headless
// Chromium run. Serves a throw-away folder with the real bridge: the built app's worker, wasm and models
// from dist/, onnxruntime-web's files, tests/bench/page/, and one real photo plus onnxruntime's input and
// logits for it from tests/data (so onnxruntime-web's answer is checked against onnxruntime's).
// Prints medians, p95 and the ratio ours/onnxruntime-web; writes tests/artifacts/models_browser.json.
//
// Run through scripts/bench_models_browser.sh (it builds and installs what this needs). Extra Chromium
// flags for experiments (e.g. `--js-flags=--no-wasm-deopt`): BENCH_CHROMIUM_ARGS="...".
import { mkdtempSync, mkdirSync, rmSync, symlinkSync, writeFileSync, existsSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { CHROMIUM_ARGS, openPage, startBridge } from "../e2e/harness.mjs";
import { medianAndP95 as stats } from "../e2e/figures.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const dist = process.env.COBOTSENSE_DIST ?? resolve(here, "../../dist");
const ortDist = join(here, "node_modules/onnxruntime-web/dist");
const testdata = resolve(here, "../data");
const IMAGE = "skimage_astronaut";
for (const needed of [join(dist, "worker.js"), ortDist, join(testdata, "images", `${IMAGE}.png`)]) {
  if (!existsSync(needed)) throw new Error(`${needed} is missing: run scripts/bench_models_browser.sh`);
}

const site = mkdtempSync(join(tmpdir(), "cobotsense-bench-"));
const links = {
  "worker.js": join(dist, "worker.js"),
  pkg: join(dist, "pkg"),
  models: join(dist, "models"),
  ort: ortDist,
  "index.html": join(here, "page/index.html"),
  "bench.mjs": join(here, "page/bench.mjs"),
  "ort_worker.mjs": join(here, "page/ort_worker.mjs"),
  "frame.png": join(testdata, "images", `${IMAGE}.png`),
  "cls_in.npy": join(testdata, "refs/models", `${IMAGE}.cls_in.npy`),
  "cls_logits.npy": join(testdata, "refs/models", `${IMAGE}.cls_logits.npy`),
};
for (const [name, target] of Object.entries(links)) symlinkSync(target, join(site, name));

const bridge = await startBridge([], { staticDir: site });
const extra = (process.env.BENCH_CHROMIUM_ARGS ?? "").split(" ").filter(Boolean);
const { browser, page, errors } = await openPage(bridge.url, { args: [...CHROMIUM_ARGS, "--disable-gpu", ...extra] });
try {
  await page.waitForFunction(() => window.benchResult, null, { timeout: 600_000, polling: 500 });
  const result = await page.evaluate(() => window.benchResult);
  if (result.error) throw new Error(`benchmark page: ${result.error}\n${errors.join("\n")}`);
  console.log(`${result.user_agent}\n${result.frame.join("x")} frame, ${result.warmup} warm-ups, medians of ${result.runs} runs (p95)`);
  console.log(`${"model alone".padEnd(46)} ${"ours (tract, worker)".padStart(22)} ${"onnxruntime-web".padStart(18)} ${"ours/ort-web".padStart(12)}`);
  for (const model of result.models) {
    model.ours.stats = stats(model.ours.ms);
    model.ort_web.stats = stats(model.ort_web.ms);
    const cell = ({ median, p95 }) => `${median.toFixed(1)} (${p95.toFixed(1)}) ms`;
    const ratio = model.ours.stats.median / model.ort_web.stats.median;
    model.ratio = ratio;
    console.log(`${model.name.padEnd(46)} ${cell(model.ours.stats).padStart(22)} ${cell(model.ort_web.stats).padStart(18)} ${ratio.toFixed(2).padStart(12)}`);
  }
  for (const model of result.models) {
    const role = stats(model.ours.role_ms);
    console.log(`${model.name}: ours with the frame's resize and the outputs' decoding ${role.median.toFixed(1)} (${role.p95.toFixed(1)}) ms`);
  }
  for (const model of result.models) {
    const total = model.ours.profile.reduce((sum, k) => sum + k.ms_per_run, 0);
    const top = model.ours.profile.slice(0, 5)
      .map((k) => `${k.kind} ${k.ms_per_run.toFixed(1)} ms (${((100 * k.ms_per_run) / total).toFixed(0)} %, ${k.nodes} nodes)`);
    console.log(`${model.name}: tract's profile in the worker, ${total.toFixed(1)} ms per run: ${top.join(", ")}`);
    // The slowest nodes: for a product, its m, k, n and the kernel tract picked.
    for (const node of model.ours.slowest.slice(0, 8)) {
      const detail = node.detail.includes("Mult: ") ? node.detail.slice(node.detail.indexOf("Mult: ")).split("; Ops")[0] : node.detail.slice(0, 100);
      console.log(`  ${node.ms_per_run.toFixed(2).padStart(6)} ms ${node.kind.padEnd(14)} ${detail}`);
    }
  }
  for (const model of result.models) {
    console.log(`${model.name}: compile ours ${model.ours.compile_ms.toFixed(0)} ms, onnxruntime-web session ${model.ort_web.create_ms.toFixed(0)} ms; checks ${JSON.stringify(model.checks)}`);
  }
  const classify = result.models.find((m) => m.role === "classify");
  if (classify.checks.ort_web_vs_onnxruntime_max_abs_diff > 1e-3 || classify.checks.ort_web_top1_id !== classify.checks.ours_top1_id) {
    throw new Error(`the two runtimes disagree on ${IMAGE}: ${JSON.stringify(classify.checks)}`);
  }
  const artifacts = resolve(here, "../artifacts");
  mkdirSync(artifacts, { recursive: true });
  writeFileSync(join(artifacts, "models_browser.json"), JSON.stringify(result, null, 1));
} finally {
  await browser.close();
  await bridge.stop();
  rmSync(site, { recursive: true, force: true });
}
