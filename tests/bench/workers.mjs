// The page's inference workers (issue 21): all three models in one worker (`?workers=1`, the page's
// default below 4 cores) against the person detector in a worker of its own beside the classifier and
// the object detector (`?workers=2`, the default from 4 cores), in the same headless Chromium build, on Chromium's fake webcam playing the
// reference clip forward then back (vtest frames 30-129, 640x480, 10 fps). Each layout is measured in
// turn (A B A B ...), ROUNDS times, for WINDOW_S seconds once the track and every model are running.
// Prints per layout: model runs per second, the person detector's frame-sent -> boxes-back latency and
// wanted -> boxes-back delay (medians over every answer), the page thread's ms per frame, and the cores
// each Chromium thread used over the window (`thread_cpu.mjs`, Linux /proc); with BENCH_BEFORE_DIST, the
// same for an older build in the same rounds and this build's latency over its; writes
// tests/artifacts/workers_bench.json.
//
// Run through scripts/bench_workers.sh (it builds what this needs).
import { rmSync, writeFileSync, mkdirSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { fakeCameraArgs, forwardThenBackY4m, openPage, startBridge, testdata } from "../e2e/harness.mjs";
import { median, PersonAnswers } from "../e2e/figures.mjs";
import { coresBetween, snapshot } from "./thread_cpu.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const ROUNDS = Number(process.env.BENCH_ROUNDS ?? 3);
const WINDOW_S = Number(process.env.BENCH_WINDOW_S ?? 20);
const LAYOUTS = [
  { name: "one worker (?workers=1)", query: "?workers=1" },
  { name: "two workers (?workers=2)", query: "?workers=2" },
];
// BENCH_BEFORE_DIST: another build's dist/ (e.g. an older commit's `scripts/build-web.sh` output, whose page
// knows `?workers=`), served by a second bridge and measured in the same rounds, so that a before/after
// comparison shares the machine's seconds (this machine's speed moved by up to 3x within an hour).
const BEFORE_DIST = process.env.BENCH_BEFORE_DIST;

/** One page of `layout` for WINDOW_S seconds: every person answer's latency and delay, runs per role. */
async function measure(clip, layout) {
  const { browser, page, errors } = await openPage(layout.bridge.url + layout.query, { args: fakeCameraArgs(clip) });
  try {
    await page.waitForFunction(() => {
      const s = window.cobotsense?.state();
      return s && s.track && s.labels.length === 3 && s.model_runs.objects > 0;
    }, null, { timeout: 120_000, polling: 200 });
    const state = () => page.evaluate(() => window.cobotsense.state());
    const first = await state();
    const started = Date.now();
    const cpuBefore = snapshot();
    const answers = new PersonAnswers(first.detect_latency_ms);
    const threadMs = [];
    while (Date.now() - started < WINDOW_S * 1e3) {
      const s = await state();
      answers.see(s);
      threadMs.push(s.timings_ms.main_thread);
      await new Promise((r) => setTimeout(r, 50));
    }
    const cores = coresBetween(cpuBefore, snapshot());
    const last = await state();
    const seconds = (Date.now() - started) / 1e3;
    const runsPerS = Object.fromEntries(["person", "classify", "objects"]
      .map((role) => [role, ((last.model_runs[role] ?? 0) - (first.model_runs[role] ?? 0)) / seconds]));
    if (errors.length) throw new Error(`${layout.name}: ${errors.join("\n")}`);
    return { latencies: answers.latencies, delays: answers.delays, runsPerS, threadMs: median(threadMs), modelMs: last.timings_ms, cores };
  } finally {
    await browser.close();
  }
}

const clip = forwardThenBackY4m(testdata("video/vtest_f030-129_640x480.y4m"));
const bridges = [{ build: "", bridge: await startBridge(["--simulate"]) }];
if (BEFORE_DIST) bridges.push({ build: "before: ", bridge: await startBridge(["--simulate"], { staticDir: BEFORE_DIST }) });
const results = bridges.flatMap(({ build, bridge }) =>
  LAYOUTS.map((layout) => ({ ...layout, name: build + layout.name, bridge, rounds: [] })));
try {
  for (let round = 0; round < ROUNDS; round++) {
    for (const result of results) result.rounds.push(await measure(clip, result));
  }
} finally {
  for (const { bridge } of bridges) bridge.stop();
  rmSync(clip, { force: true });
}

console.log(`${ROUNDS} rounds of ${WINDOW_S} s per layout, alternating; medians over every person answer`);
console.log(["layout", "person/s", "classify/s", "objects/s", "sent->boxes ms", "wanted->boxes ms", "answers",
  "page ms/frame"].join(" | "));
for (const result of results) {
  const all = (key) => result.rounds.flatMap((r) => r[key]);
  const runs = (role) => median(result.rounds.map((r) => r.runsPerS[role]));
  result.summary = {
    runs_per_s: { person: runs("person"), classify: runs("classify"), objects: runs("objects") },
    sent_to_boxes_ms: median(all("latencies")),
    wanted_to_boxes_ms: median(all("delays")),
    answers: all("latencies").length,
    page_ms_per_frame: median(result.rounds.map((r) => r.threadMs)),
  };
  const s = result.summary;
  console.log([result.name, s.runs_per_s.person.toFixed(2), s.runs_per_s.classify.toFixed(2),
    s.runs_per_s.objects.toFixed(2), s.sent_to_boxes_ms.toFixed(0), s.wanted_to_boxes_ms.toFixed(0), s.answers,
    s.page_ms_per_frame.toFixed(2)].join(" | "));
}
for (const result of results) {
  result.rounds.forEach((round, i) => {
    const total = round.cores.reduce((sum, [, cores]) => sum + cores, 0);
    const top = round.cores.slice(0, 8).map(([key, cores]) => `${key} ${cores.toFixed(2)}`).join(", ");
    console.log(`${result.name}, round ${i + 1}: Chromium used ${total.toFixed(2)} cores: ${top}`);
  });
}
const [one, two, beforeOne, beforeTwo] = results.map((r) => r.summary);
for (const [label, now, before] of [["one worker", one, beforeOne], ["two workers", two, beforeTwo]]) {
  if (!before) continue;
  console.log(`${label}, this build / before: sent->boxes ${(now.sent_to_boxes_ms / before.sent_to_boxes_ms).toFixed(2)}x, ` +
    `wanted->boxes ${(now.wanted_to_boxes_ms / before.wanted_to_boxes_ms).toFixed(2)}x`);
}
console.log(`two/one: wanted->boxes ${(two.wanted_to_boxes_ms / one.wanted_to_boxes_ms).toFixed(2)}x, ` +
  `sent->boxes ${(two.sent_to_boxes_ms / one.sent_to_boxes_ms).toFixed(2)}x, background runs/s ` +
  `${((two.runs_per_s.classify + two.runs_per_s.objects) / (one.runs_per_s.classify + one.runs_per_s.objects)).toFixed(2)}x`);
mkdirSync(join(here, "../artifacts"), { recursive: true });
writeFileSync(join(here, "../artifacts/workers_bench.json"), JSON.stringify(results.map(({ bridge, ...r }) => r), null, 1));
