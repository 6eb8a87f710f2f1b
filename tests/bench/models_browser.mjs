// Browser benchmark of the three models (issue 4): the app's inference worker (tract-onnx, wasm32 +
// SIMD128) against onnxruntime-web (npm, wasm backend, one thread) on the same ONNX files, in one headless
// Chromium run. Serves a throw-away folder with the real bridge: the built app's worker, wasm and models
// from dist/, onnxruntime-web's files, tests/bench/page/, and one real photo plus onnxruntime's input and
// logits for it from tests/data (so onnxruntime-web's answer is checked against onnxruntime's).
// Prints medians, p95 and the ratio ours/onnxruntime-web (of the medians, and the median of the ratios of
// runs made back to back); writes tests/artifacts/models_browser.json. BENCH_PAGES=20 runs 20 pages, each
// in a new browser, and prints the slow pages per model and runtime.
//
// Run through scripts/bench_models_browser.sh (it builds and installs what this needs). Extra Chromium
// flags for experiments (e.g. `--js-flags=--no-wasm-deopt`): BENCH_CHROMIUM_ARGS="...".
import { mkdtempSync, mkdirSync, rmSync, symlinkSync, writeFileSync, existsSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { CHROMIUM_ARGS, openPage, startBridge } from "../e2e/harness.mjs";
import { median, medianAndP95 as stats } from "../e2e/figures.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const dist = process.env.COBOTSENSE_DIST ?? resolve(here, "../../dist");
const ortDist = join(here, "node_modules/onnxruntime-web/dist");
const testdata = resolve(here, "../data");
// Pages in a row (BENCH_PAGES, default 1): more than one prints each page's medians and the slow pages.
const PAGES = Number(process.env.BENCH_PAGES ?? 1);
if (!Number.isInteger(PAGES) || PAGES < 1) throw new Error(`BENCH_PAGES=${process.env.BENCH_PAGES}: a whole number of pages, 1 or more`);
// The runs' order in a page (BENCH_ORDER): `each` (a model's runs one after another, the default),
// `interleaved` (one run of each model in turn, as the app's worker runs them), or `both` (pages of each
// order alternating: what the other models' runs in between cost).
const ORDERS = { each: ["each"], interleaved: ["interleaved"], both: ["each", "interleaved"] }[process.env.BENCH_ORDER ?? "each"];
if (!ORDERS) throw new Error(`BENCH_ORDER=${process.env.BENCH_ORDER}: each, interleaved or both`);
// Idle ms before each run (BENCH_GAP_MS, default 0): the workers waiting, as the app's worker waits for the
// camera's next frame, against runs back to back.
const GAP_MS = Number(process.env.BENCH_GAP_MS ?? 0);
if (!Number.isFinite(GAP_MS) || GAP_MS < 0) throw new Error(`BENCH_GAP_MS=${process.env.BENCH_GAP_MS}: idle ms, 0 or more`);
/** A page whose median is this many times the fastest page's is a slow page. */
const SLOW = 1.3;
/** Issue 21 point 3's goal for ours / onnxruntime-web in every page. */
const TARGET = 0.8;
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

/** The page's figures for one model: medians, p95, the ratio of the medians and the pairs' median ratio. */
function figures(model) {
  model.ours.stats = stats(model.ours.ms);
  model.ort_web.stats = stats(model.ort_web.ms);
  model.ratio = model.ours.stats.median / model.ort_web.stats.median;
  // Run i of each runtime is one pair (back to back): the median of their ratios.
  model.paired_ratio = median(model.ours.ms.map((ms, i) => ms / model.ort_web.ms[i]));
}

/** One page's full printout: the table, the roles, tract's profile in the worker, compile times. */
function printPage(result) {
  console.log(`${result.user_agent}\n${result.frame.join("x")} frame, ${result.warmup} warm-ups, medians of ${result.runs} runs in pairs (p95), runs ${result.order}`);
  console.log(`${"model alone".padEnd(46)} ${"ours (tract, worker)".padStart(22)} ${"onnxruntime-web".padStart(18)} ${"ours/ort-web".padStart(12)} ${"pairs".padStart(6)}`);
  const cell = ({ median: m, p95 }) => `${m.toFixed(1)} (${p95.toFixed(1)}) ms`;
  for (const model of result.models) {
    console.log(`${model.name.padEnd(46)} ${cell(model.ours.stats).padStart(22)} ${cell(model.ort_web.stats).padStart(18)} ${model.ratio.toFixed(2).padStart(12)} ${model.paired_ratio.toFixed(2).padStart(6)}`);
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
}

/**
 * Over several pages, per model: each page's medians, and the slow pages, those where a runtime's median is
 * SLOW times its fastest page's or more (issue 21 point 3: tract's code held in a slower V8 state for the
 * whole page; onnxruntime-web slow in the same page points at the machine instead).
 */
function printSummary(pages, order) {
  console.log(`\n${pages.length} pages, runs ${order}: ours / onnxruntime-web medians (ratio of medians, median of the pairs' ratios)`);
  const names = pages[0].models.map((m) => m.name);
  console.log(["page", ...names.map((n) => n.slice(0, 30).padStart(34))].join(" "));
  pages.forEach((page, p) => {
    const cells = page.models.map((m) => `${m.ours.stats.median.toFixed(1)} / ${m.ort_web.stats.median.toFixed(1)} (${m.ratio.toFixed(2)}, ${m.paired_ratio.toFixed(2)})`);
    console.log([String(p + 1).padStart(4), ...cells.map((c) => c.padStart(34))].join(" "));
  });
  const summary = names.map((name, i) => {
    const ours = pages.map((page) => page.models[i].ours.stats.median);
    const ort = pages.map((page) => page.models[i].ort_web.stats.median);
    const oursSlow = ours.map((ms) => ms >= SLOW * Math.min(...ours));
    const ortSlow = ort.map((ms) => ms >= SLOW * Math.min(...ort));
    const ratios = pages.map((page) => page.models[i].ratio);
    const paired = pages.map((page) => page.models[i].paired_ratio);
    return {
      name,
      ours_slow_pages: oursSlow.filter(Boolean).length,
      ours_slow_alone: oursSlow.filter((slow, p) => slow && !ortSlow[p]).length,
      ort_web_slow_pages: ortSlow.filter(Boolean).length,
      ratio_range: [Math.min(...ratios), Math.max(...ratios)],
      paired_ratio_range: [Math.min(...paired), Math.max(...paired)],
      pages_over_target: ratios.filter((r) => r > TARGET).length,
    };
  });
  for (const s of summary) {
    const range = ([a, b]) => `${a.toFixed(2)}-${b.toFixed(2)}`;
    console.log(`${s.name}: ours slow (>= ${SLOW}x its fastest page) in ${s.ours_slow_pages} pages, ${s.ours_slow_alone} of them with onnxruntime-web not slow; onnxruntime-web slow in ${s.ort_web_slow_pages}; ours/ort-web ${range(s.ratio_range)} (pairs ${range(s.paired_ratio_range)}), over ${TARGET} in ${s.pages_over_target} pages`);
  }
  return summary;
}

const bridge = await startBridge([], { staticDir: site });
const extra = (process.env.BENCH_CHROMIUM_ARGS ?? "").split(" ").filter(Boolean);
const pages = [];
try {
  for (let p = 0; p < PAGES; p++) {
    // A new browser per page: each page starts from a new V8, as a user's visit does.
    const order = ORDERS[p % ORDERS.length];
    const { browser, page, errors } = await openPage(`${bridge.url}?order=${order}&gap_ms=${GAP_MS}`, { args: [...CHROMIUM_ARGS, "--disable-gpu", ...extra] });
    try {
      await page.waitForFunction(() => window.benchResult, null, { timeout: 600_000, polling: 500 });
      const result = await page.evaluate(() => window.benchResult);
      if (result.error) throw new Error(`benchmark page: ${result.error}\n${errors.join("\n")}`);
      result.models.forEach(figures);
      if (PAGES === 1) printPage(result);
      else console.log(`page ${p + 1} of ${PAGES} (${order}): ${result.models.map((m) => `${m.ours.stats.median.toFixed(1)} / ${m.ort_web.stats.median.toFixed(1)} ms`).join(", ")}`);
      const classify = result.models.find((m) => m.role === "classify");
      if (classify.checks.ort_web_vs_onnxruntime_max_abs_diff > 1e-3 || classify.checks.ort_web_top1_id !== classify.checks.ours_top1_id) {
        throw new Error(`the two runtimes disagree on ${IMAGE}: ${JSON.stringify(classify.checks)}`);
      }
      pages.push(result);
    } finally {
      await browser.close();
    }
  }
  const summary = PAGES > 1
    ? Object.fromEntries(ORDERS.map((order) => [order, printSummary(pages.filter((page) => page.order === order), order)]))
    : undefined;
  const artifacts = resolve(here, "../artifacts");
  mkdirSync(artifacts, { recursive: true });
  writeFileSync(join(artifacts, "models_browser.json"), JSON.stringify({ pages, summary }, null, 1));
} finally {
  await bridge.stop();
  rmSync(site, { recursive: true, force: true });
}
