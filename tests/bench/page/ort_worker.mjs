// onnxruntime-web in a Web Worker (as the app runs tract): wasm backend, one thread, every graph
// optimisation. Messages, answered one for one:
//   {kind: "load", url, inputName, shape, input?} -> {createMs}   (a session of `url`, fed `input` or a fixed pattern)
//   {kind: "run", url, output?} -> {ms, firstOutput?}            (one timed `session.run`; its first output if asked)
//   {kind: "release", url} -> {}
// One run per message lets the page interleave these runs with ours (the same seconds of the machine).
import * as ort from "./ort/ort.wasm.min.mjs";

ort.env.wasm.numThreads = 1;
ort.env.wasm.proxy = false;
ort.env.wasm.wasmPaths = new URL("./ort/", self.location.href).href;

/** The sessions loaded, by their model's url: {session, feeds}. */
const sessions = new Map();

async function load(data) {
  const bytes = await (await fetch(data.url)).arrayBuffer();
  const created = performance.now();
  const session = await ort.InferenceSession.create(new Uint8Array(bytes), {
    executionProviders: ["wasm"],
    graphOptimizationLevel: "all",
  });
  const createMs = performance.now() - created;
  const size = data.shape.reduce((a, b) => a * b, 1);
  const values = data.input ?? Float32Array.from({ length: size }, (_, i) => Math.sin(i * 0.37));
  sessions.set(data.url, { session, feeds: { [data.inputName]: new ort.Tensor("float32", values, data.shape) } });
  return { createMs };
}

async function run(data) {
  const loaded = sessions.get(data.url);
  if (!loaded) throw new Error(`${data.url}: run before load`);
  const { session, feeds } = loaded;
  const started = performance.now();
  const outputs = await session.run(feeds);
  const ms = performance.now() - started;
  return { ms, firstOutput: data.output ? Array.from(outputs[session.outputNames[0]].data) : undefined };
}

async function release(data) {
  await sessions.get(data.url)?.session.release();
  sessions.delete(data.url);
  return {};
}

const HANDLERS = { load, run, release };

onmessage = async ({ data }) => {
  try {
    const handler = HANDLERS[data.kind];
    if (!handler) throw new Error(`unknown message kind ${data.kind}`);
    postMessage(await handler(data));
  } catch (error) {
    postMessage({ error: String(error?.stack ?? error) });
  }
};
