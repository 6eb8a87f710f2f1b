// Shared end-to-end harness: starts the real bridge binary on a free port serving the real built app,
// and launches Debian's Chromium through playwright-core with the flags from ../shared/TOOLCHAIN.md.
import { spawn } from "node:child_process";
import { createInterface } from "node:readline";
import { chromium } from "playwright-core";

export const CHROMIUM_ARGS = [
  "--no-sandbox", "--disable-dev-shm-usage", "--disable-background-networking",
  "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
  "--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-vulkan=swiftshader",
  "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
];

function required(name) {
  const value = process.env[name];
  if (!value) throw new Error(`${name} is not set: run the end-to-end tests through scripts/test.sh`);
  return value;
}

/** Starts `cobotsense bridge` and resolves once it prints the URL it serves. */
export async function startBridge(
  extraArgs = [],
  { staticDir = required("COBOTSENSE_DIST"), listen = "127.0.0.1:0" } = {},
) {
  const bin = required("COBOTSENSE_BIN");
  const child = spawn(bin, ["bridge", "--listen", listen, "--static", staticDir, ...extraArgs], {
    stdio: ["ignore", "pipe", "pipe"],
  });
  const stderr = [];
  child.stderr.on("data", (chunk) => stderr.push(chunk));
  const url = await new Promise((resolve, reject) => {
    const lines = createInterface({ input: child.stdout });
    lines.on("line", (line) => {
      const match = line.match(/^cobotsense: open (http:\/\/\S+)$/);
      if (match) resolve(match[1]);
    });
    child.on("exit", (code) => reject(new Error(`bridge exited (${code}): ${Buffer.concat(stderr)}`)));
  });
  const exited = new Promise((resolve) => child.on("exit", resolve));
  return {
    url,
    /** Stops the bridge; await it to know the port is free again. */
    stop: () => { child.kill("SIGTERM"); return exited; },
    stderr: () => Buffer.concat(stderr).toString(),
  };
}

/**
 * Flags for camera tests: a fake webcam playing `y4m` (absolute path), and no GPU. Under SwiftShader,
 * reading a video frame back into a canvas costs ~26 ms on these machines (a software GPU artefact; with
 * the CPU path it is ~2 ms, as on a machine with a real GPU), which would swamp the per-frame numbers.
 */
export function fakeCameraArgs(y4m) {
  return [
    "--no-sandbox", "--disable-dev-shm-usage", "--disable-background-networking", "--disable-component-update",
    "--disable-sync", "--no-first-run", "--disable-quic", "--disable-gpu",
    "--use-fake-device-for-media-stream", "--use-fake-ui-for-media-stream",
    ...(y4m ? [`--use-file-for-fake-video-capture=${y4m}`] : []),
  ];
}

/** A headless Chromium page that records every console error and uncaught exception. */
export async function openPage(url, { args = CHROMIUM_ARGS } = {}) {
  const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args });
  const page = await browser.newPage();
  const errors = [];
  page.on("console", (message) => { if (message.type() === "error") errors.push(message.text()); });
  page.on("pageerror", (error) => errors.push(String(error)));
  page.on("requestfailed", (request) => errors.push(`request failed: ${request.url()}`));
  await page.goto(url);
  return { browser, page, errors };
}
