// An inference worker's bootstrap. Its first message is { module }: the worker's wasm (web/worker, with
// tract), compiled once by the page for all its workers (a WebAssembly.Module is shared, not copied).
// Instantiated, the wasm takes every later message.
import init from "./pkg/cobotsense_worker.js";
self.onmessage = (event) => {
  self.onmessage = null;
  const module = event.data?.module;
  const started = module instanceof WebAssembly.Module
    ? init({ module_or_path: module })
    : Promise.reject(new Error("the first message must be { module: WebAssembly.Module }"));
  started.catch((error) => {
    postMessage({ json: JSON.stringify({ kind: "failed", message: `worker failed to start: ${error}` }) });
  });
};
