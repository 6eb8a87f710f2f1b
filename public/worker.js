// The inference worker's bootstrap: loads the worker's wasm (web/worker), which takes the messages.
import init from "./pkg/cobotsense_worker.js";
init().catch((error) => {
  postMessage({ json: JSON.stringify({ kind: "model", role: "person", state: { state: "failed", message: "worker failed to start: " + error } }) });
});
