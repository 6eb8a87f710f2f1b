// Shared end-to-end harness: starts the real bridge binary on a free port serving the real built app,
// and launches Debian's Chromium through playwright-core with the flags of docs/toolchain.md; finds the
// project's test data (tests/data/).
import { spawn } from "node:child_process";
import { closeSync, existsSync, mkdirSync, openSync, readFileSync, writeSync } from "node:fs";
import { tmpdir } from "node:os";
import { basename, resolve } from "node:path";
import { createInterface } from "node:readline";
import { chromium } from "playwright-core";

/** `tests/data/<relative>`; throws, naming the command that makes it, when the file is missing. */
export function testdata(relative) {
  const path = resolve(import.meta.dirname, "../data", relative);
  if (!existsSync(path)) {
    throw new Error(`test data ${path} is missing: run scripts/testdata.sh (tests/data/README.md says what it is)`);
  }
  return path;
}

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

/**
 * Starts `cobotsense bridge` (or `subcommand`, e.g. `hub`) and resolves once it prints the URL it serves.
 * `staticDir: null` serves the app built into the binary; `cwd` is the bridge's working folder.
 */
export async function startBridge(
  extraArgs = [],
  { staticDir = required("COBOTSENSE_DIST"), listen = "127.0.0.1:0", subcommand = "bridge", cwd } = {},
) {
  const bin = required("COBOTSENSE_BIN");
  const staticArgs = staticDir === null ? [] : ["--static", staticDir];
  const child = spawn(bin, [subcommand, "--listen", listen, ...staticArgs, ...extraArgs], {
    stdio: ["ignore", "pipe", "pipe"],
    cwd,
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

/**
 * `y4m` (8-bit 4:2:0) played forward then backward, as a new clip in the temp folder (one per process): Chromium's
 * fake webcam loops its file, and a clip's end jumping back to its start moves every person at once, which
 * no real camera does. Forward then backward, the people walk on without a jump.
 */
export function forwardThenBackY4m(y4m) {
  const out = resolve(tmpdir(), "cobotsense-e2e", `${process.pid}_${basename(y4m, ".y4m")}_forward-back.y4m`);
  const bytes = readFileSync(y4m);
  const headerEnd = bytes.indexOf(0x0a);
  const header = bytes.subarray(0, headerEnd).toString("latin1");
  const tag = (letter) => header.split(" ").find((t) => t.startsWith(letter))?.slice(1);
  const [width, height] = [Number(tag("W")), Number(tag("H"))];
  const chroma = tag("C") ?? "420";
  if (!header.startsWith("YUV4MPEG2 ") || !(width > 0 && height > 0) || !chroma.startsWith("420")) {
    throw new Error(`${y4m}: not an 8-bit 4:2:0 YUV4MPEG2 clip (header "${header}")`);
  }
  const pictureBytes = width * height + 2 * Math.ceil(width / 2) * Math.ceil(height / 2);
  const frames = [];
  for (let at = headerEnd + 1; at < bytes.length;) {
    const lineEnd = bytes.indexOf(0x0a, at);
    if (lineEnd < 0 || bytes.subarray(at, at + 5).toString("latin1") !== "FRAME") {
      throw new Error(`${y4m}: no FRAME header at byte ${at}`);
    }
    const picture = bytes.subarray(lineEnd + 1, lineEnd + 1 + pictureBytes);
    if (picture.length !== pictureBytes) throw new Error(`${y4m}: the last frame is cut short`);
    frames.push(picture);
    at = lineEnd + 1 + pictureBytes;
  }
  // 0, 1, ..., n-1, n-2, ..., 1: the loop back to 0 then continues the walk too.
  const order = [...frames.keys(), ...[...frames.keys()].reverse().slice(1, -1)];
  mkdirSync(resolve(out, ".."), { recursive: true });
  const fd = openSync(out, "w");
  writeSync(fd, bytes.subarray(0, headerEnd + 1));
  for (const index of order) {
    writeSync(fd, "FRAME\n");
    writeSync(fd, frames[index]);
  }
  closeSync(fd);
  return out;
}

/** A headless Chromium page that records every console error and uncaught exception. */
export async function openPage(url, { args = CHROMIUM_ARGS, init } = {}) {
  const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args });
  const page = await browser.newPage();
  // `init` runs in the page before any of its scripts (e.g. to take an API away, as an older browser would).
  if (init) await page.addInitScript(init);
  const errors = [];
  page.on("console", (message) => { if (message.type() === "error") errors.push(message.text()); });
  page.on("pageerror", (error) => errors.push(String(error)));
  page.on("requestfailed", (request) => errors.push(`request failed: ${request.url()}`));
  await page.goto(url);
  return { browser, page, errors };
}

/** Waits (polling every 100 ms) until `predicate(arg)` is true in the page. */
export const waitFor = async (page, predicate, arg, timeout = 30_000) =>
  page.waitForFunction(predicate, arg, { timeout, polling: 100 });

/**
 * Pixel statistics of a PNG screenshot, decoded in the page: how many pixels lie within `tolerance` (sum of
 * |difference|) of each colour in `colours`, and the count and bounding box of the pixels that are not the
 * `background` colour, ignoring an `inset`-pixel border.
 */
export async function pixelStats(page, shot, { colours = [], background, tolerance = 30, inset = 0 }) {
  return page.evaluate(async ([b64, colours, background, tolerance, inset]) => {
    const bitmap = await createImageBitmap(await (await fetch(`data:image/png;base64,${b64}`)).blob());
    const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    const ctx = canvas.getContext("2d");
    ctx.drawImage(bitmap, 0, 0);
    const [w, h] = [bitmap.width, bitmap.height];
    const px = ctx.getImageData(0, 0, w, h).data;
    const near = (i, rgb, tol) =>
      Math.abs(px[i] - rgb[0]) + Math.abs(px[i + 1] - rgb[1]) + Math.abs(px[i + 2] - rgb[2]) <= tol;
    const counts = colours.map(() => 0);
    const drawn = { n: 0, x0: w, y0: h, x1: -1, y1: -1 };
    for (let y = inset; y < h - inset; y++) {
      for (let x = inset; x < w - inset; x++) {
        const i = 4 * (y * w + x);
        colours.forEach(([rgb, tol], k) => { if (near(i, rgb, tol)) counts[k]++; });
        if (background && !near(i, background, tolerance)) {
          Object.assign(drawn, {
            n: drawn.n + 1, x0: Math.min(drawn.x0, x), y0: Math.min(drawn.y0, y),
            x1: Math.max(drawn.x1, x), y1: Math.max(drawn.y1, y),
          });
        }
      }
    }
    return { w, h, total: (w - 2 * inset) * (h - 2 * inset), counts, drawn };
  }, [shot.toString("base64"), colours, background, tolerance, inset]);
}
