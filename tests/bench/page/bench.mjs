// The benchmark itself, in the page: for each model, the app's worker (tract) and onnxruntime-web, each in
// its own worker, WARMUP then RUNS runs in pairs (one of each, one at a time, the order alternating from
// pair to pair, so that both runtimes share the machine's good and bad seconds). Ours is the model alone
// as the worker times it (`model_ms`: the same span as onnxruntime-web's `session.run` on a tensor of the
// model's input shape); the whole role (frame resize + normalisation, model, decoding + NMS) is kept beside it (`role_ms`).
const WARMUP = 3;
const RUNS = 30;
const MODELS = [
  { role: "classify", card: "models/efficientnet_lite0.json" },
  { role: "person", card: "models/person_ssdlite_mbv2.json" },
  { role: "objects", card: "models/ssd_mbv2_oidv4.json" },
];

const GAP_MS = Number(new URLSearchParams(location.search).get("gap_ms") ?? 0);

const log = (line) => { document.getElementById("log").textContent += "\n" + line; };

/** Messages of `worker`, awaited one at a time. */
function inbox(worker, unpack = (data) => data) {
  const waiting = [];
  const queued = [];
  worker.onmessage = ({ data }) => {
    const message = unpack(data);
    if (waiting.length) waiting.shift()(message); else queued.push(message);
  };
  worker.onerror = (event) => { throw new Error(`worker error: ${event.message}`); };
  return () => (queued.length ? Promise.resolve(queued.shift()) : new Promise((r) => waiting.push(r)));
}

/** A little-endian float32 `.npy` file's values. */
async function npy(url) {
  const bytes = await (await fetch(url)).arrayBuffer();
  const view = new DataView(bytes);
  const major = view.getUint8(6);
  const headerLength = major === 1 ? view.getUint16(8, true) : view.getUint32(8, true);
  const start = (major === 1 ? 10 : 12) + headerLength;
  const header = new TextDecoder().decode(bytes.slice(major === 1 ? 10 : 12, start));
  if (!header.includes("'<f4'")) throw new Error(`${url}: not little-endian float32: ${header}`);
  return new Float32Array(bytes.slice(start));
}

async function frameRgba(url) {
  const bitmap = await createImageBitmap(await (await fetch(url)).blob());
  const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
  const context = canvas.getContext("2d");
  context.drawImage(bitmap, 0, 0);
  return context.getImageData(0, 0, bitmap.width, bitmap.height);
}

const argmax = (values) => values.reduce((best, v, i) => (v > values[best] ? i : best), 0);

/** One run of `role` in our worker on `frame`: the model alone and the whole role, ms, and its outcome. */
async function runOurs(ours, fromOurs, frame, role, id) {
  const pixels = frame.data.slice().buffer;
  const json = JSON.stringify({ kind: "frame", id, width: frame.width, height: frame.height, roles: [role], threshold: 0.5 });
  ours.postMessage({ json, pixels }, [pixels]);
  const { outcome, ms, model_ms } = (await fromOurs()).outcomes[0];
  if (outcome.output === "failed") throw new Error(`${role}: ${outcome.message}`);
  return { modelMs: model_ms, roleMs: ms, outcome };
}

/** One message to onnxruntime-web's worker and its answer. */
async function askOrt(ortWorker, fromOrt, message, what) {
  ortWorker.postMessage(message);
  const answer = await fromOrt();
  if (answer.error) throw new Error(`onnxruntime-web, ${what}: ${answer.error}`);
  return answer;
}

/** Loads `model` in both workers: its card, file, our load state and onnxruntime-web's session time. */
async function prepare(model, { ours, fromOurs, ortWorker, fromOrt }) {
  const card = await (await fetch(model.card)).json();
  // Ours: load (download + compile).
  ours.postMessage({ json: JSON.stringify({ kind: "load", role: model.role, card_url: model.card }) });
  let state;
  do state = (await fromOurs()).state; while (state.state === "downloading" || state.state === "compiling");
  if (state.state !== "ready") throw new Error(`${model.card}: ${JSON.stringify(state)}`);
  // onnxruntime-web: a session of the same file.
  const { width, height, layout, name: inputName } = card.input;
  const shape = layout === "NCHW" ? [1, 3, height, width] : [1, height, width, 3];
  const input = model.role === "classify" ? await npy("cls_in.npy") : undefined;
  const file = model.card.replace(/[^/]*$/, card.file);
  const { createMs } = await askOrt(ortWorker, fromOrt, { kind: "load", url: file, inputName, shape, input }, file);
  return { ...model, card, file, shape, state, createMs, oursMs: [], oursRoleMs: [], ortMs: [] };
}

/** Run `i` of `model`: one of each runtime back to back, the order alternating with `i`. */
async function pair(model, i, frame, { ours, fromOurs, ortWorker, fromOrt }) {
  const steps = [
    async () => {
      const run = await runOurs(ours, fromOurs, frame, model.role, i);
      model.lastOutcome = run.outcome;
      if (i >= WARMUP) {
        model.oursMs.push(run.modelMs);
        model.oursRoleMs.push(run.roleMs);
      }
    },
    async () => {
      const output = i === WARMUP + RUNS - 1;
      const run = await askOrt(ortWorker, fromOrt, { kind: "run", url: model.file, output }, model.file);
      if (output) model.ortOutput = run.firstOutput;
      if (i >= WARMUP) model.ortMs.push(run.ms);
    },
  ];
  if (i % 2) steps.reverse();
  for (const step of steps) {
    // ?gap_ms=N: each run after N ms of idle workers, as the app's worker waits for the camera's next frame.
    if (GAP_MS) await new Promise((resolve) => setTimeout(resolve, GAP_MS));
    await step();
  }
}

async function main() {
  const frame = await frameRgba("frame.png");
  const ours = new Worker("worker.js", { type: "module" });
  const fromOurs = inbox(ours, (data) => JSON.parse(data.json));
  // The worker's first message is its compiled wasm (as the app's page gives it).
  ours.postMessage({ module: await WebAssembly.compileStreaming(fetch("pkg/cobotsense_worker_bg.wasm")) });
  const ortWorker = new Worker("ort_worker.mjs", { type: "module" });
  const fromOrt = inbox(ortWorker);
  const workers = { ours, fromOurs, ortWorker, fromOrt };
  const ready = await fromOurs();
  if (ready.kind !== "ready") throw new Error(`our worker: ${JSON.stringify(ready)}`);
  // ?order=interleaved: every model loaded, then one pair of each model in turn (as the app's worker takes
  // them: each run after another model's, its weights no longer in the caches); else (`each`) a model's
  // runs one after another, each model loaded and released in turn.
  const interleaved = new URLSearchParams(location.search).get("order") === "interleaved";
  const models = [];
  if (interleaved) {
    for (const model of MODELS) models.push(await prepare(model, workers));
    for (let i = 0; i < WARMUP + RUNS; i++) {
      for (const model of models) await pair(model, i, frame, workers);
    }
    for (const model of models) await askOrt(ortWorker, fromOrt, { kind: "release", url: model.file }, model.file);
  } else {
    for (const model of MODELS) {
      const prepared = await prepare(model, workers);
      for (let i = 0; i < WARMUP + RUNS; i++) await pair(prepared, i, frame, workers);
      await askOrt(ortWorker, fromOrt, { kind: "release", url: prepared.file }, prepared.file);
      models.push(prepared);
    }
  }
  const results = [];
  for (const model of models) {
    log(`${model.card.name}: done`);
    const checks = {};
    if (model.role === "classify") {
      // onnxruntime-web ran the model right: its logits for onnxruntime's own input tensor.
      const reference = await npy("cls_logits.npy");
      checks.ort_web_vs_onnxruntime_max_abs_diff = Math.max(...model.ortOutput.map((v, i) => Math.abs(v - reference[i])));
      checks.ort_web_top1_id = argmax(model.ortOutput);
      checks.ours_top1_id = model.lastOutcome.labels[0].id;
    } else {
      checks.ours_detections = model.lastOutcome.detections.length;
    }
    results.push({
      role: model.role, name: model.card.name, file: model.card.file, shape: model.shape,
      ours: { ms: model.oursMs, role_ms: model.oursRoleMs, compile_ms: model.state.compile_ms },
      ort_web: { ms: model.ortMs, create_ms: model.createMs },
      checks,
    });
  }
  // Where tract's time goes in this browser: each node timed, per operator kind. Last, because the
  // profiling's own calls change how V8 has tiered tract's code, and with it the later timings.
  for (const result of results) {
    ours.postMessage({ json: JSON.stringify({ kind: "profile", role: result.role, runs: 5 }) });
    const profile = await fromOurs();
    if (profile.kind !== "profile" || profile.problem) throw new Error(`profile: ${JSON.stringify(profile)}`);
    result.ours.profile = profile.kinds;
    result.ours.slowest = profile.slowest;
  }
  ours.terminate();
  ortWorker.terminate();
  return {
    user_agent: navigator.userAgent, frame: [frame.width, frame.height], warmup: WARMUP, runs: RUNS,
    order: interleaved ? "interleaved" : "each", models: results,
  };
}

main().then(
  (result) => { window.benchResult = result; log("done"); },
  (error) => { window.benchResult = { error: String(error?.stack ?? error) }; log(String(error)); },
);
