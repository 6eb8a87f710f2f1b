// onnxruntime-web in a Web Worker (as the app runs tract): wasm backend, one thread, every graph
// optimisation. One message per model: {url, inputName, shape, input?, warmup, runs} -> the times.
import * as ort from "./ort/ort.wasm.min.mjs";

ort.env.wasm.numThreads = 1;
ort.env.wasm.proxy = false;
ort.env.wasm.wasmPaths = new URL("./ort/", self.location.href).href;

onmessage = async ({ data }) => {
  try {
    const bytes = await (await fetch(data.url)).arrayBuffer();
    const created = performance.now();
    const session = await ort.InferenceSession.create(new Uint8Array(bytes), {
      executionProviders: ["wasm"],
      graphOptimizationLevel: "all",
    });
    const createMs = performance.now() - created;
    const size = data.shape.reduce((a, b) => a * b, 1);
    const values = data.input ?? Float32Array.from({ length: size }, (_, i) => Math.sin(i * 0.37));
    const feeds = { [data.inputName]: new ort.Tensor("float32", values, data.shape) };
    let outputs;
    for (let i = 0; i < data.warmup; i++) outputs = await session.run(feeds);
    const ms = [];
    for (let i = 0; i < data.runs; i++) {
      const started = performance.now();
      outputs = await session.run(feeds);
      ms.push(performance.now() - started);
    }
    const first = outputs[session.outputNames[0]];
    postMessage({ ms, createMs, firstOutput: Array.from(first.data), outputNames: session.outputNames });
    await session.release();
  } catch (error) {
    postMessage({ error: String(error?.stack ?? error) });
  }
};
