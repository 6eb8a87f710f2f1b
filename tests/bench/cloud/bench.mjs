// The benchmark page of tests/bench/cloud_view.mjs: the same N points drawn by the app's 3D view renderer
// (its own wasm: `CloudBench`, wgpu on WebGPU and on WebGL2) and by three.js (`THREE.Points`, WebGL2), each
// on a fresh 640x480 canvas, from one requestAnimationFrame loop that turns the camera a little every
// frame. Frame time: the interval between consecutive animation frames (what the page can show), after
// warm-up frames. Points are PX_POINT pixels wide on screen whatever their depth (no size attenuation),
// the same view matrix for all (ours, handed to three.js as its projection), the same RGB colours.
import init, { CloudBench } from "./pkg/cobotsense_web.js";
import * as THREE from "./three/three.module.js";

const WIDTH = 640;
const HEIGHT = 480;
const PX_POINT = 3;
/** Points on a grid (cols x rows) over a gently waved surface 2 m ahead, so the view has depth. */
const GRIDS = [[160, 120], [640, 480], [1600, 1250]];
const WARMUP = 5;
const MAX_FRAMES = 60;
/** Stop a case after this long once it has MIN_FRAMES (a software GPU takes seconds per frame at 2 M). */
const MAX_MS = 15_000;
const MIN_FRAMES = 8;
const YAW_PER_FRAME = 0.004;
const BACKGROUND = [0.06, 0.07, 0.09];

function points([cols, rows]) {
  const n = cols * rows;
  const positions = new Float32Array(3 * n);
  const colors = new Uint8Array(3 * n);
  for (let v = 0; v < rows; v++) {
    for (let u = 0; u < cols; u++) {
      const i = 3 * (v * cols + u);
      positions[i] = (u / (cols - 1) - 0.5) * 1.6;
      positions[i + 1] = (v / (rows - 1) - 0.5) * 1.2;
      positions[i + 2] = 2 + 0.15 * Math.sin((6 * u) / cols) * Math.cos((6 * v) / rows);
      colors[i] = Math.round((255 * u) / (cols - 1));
      colors[i + 1] = Math.round((255 * v) / (rows - 1));
      colors[i + 2] = 128;
    }
  }
  return { n, positions, colors };
}

function canvas() {
  const element = document.createElement("canvas");
  element.width = WIDTH;
  element.height = HEIGHT;
  document.body.append(element);
  return element;
}

/** Calls draw(frame) once per animation frame; resolves with the frame intervals and draw-call times. */
function run(draw) {
  return new Promise((resolve, reject) => {
    const stamps = [];
    const drawMs = [];
    let started;
    const frame = (timestamp) => {
      try {
        const n = stamps.length;
        const before = performance.now();
        draw(n);
        drawMs.push(performance.now() - before);
        stamps.push(timestamp);
        if (n === WARMUP) started = performance.now();
        const timed = n - WARMUP;
        const more = timed < MAX_FRAMES && (timed < MIN_FRAMES || performance.now() - (started ?? 0) < MAX_MS);
        if (more) requestAnimationFrame(frame);
        else {
          const frameMs = stamps.slice(WARMUP + 1).map((t, k) => t - stamps[WARMUP + k]);
          resolve({ frame_ms: frameMs, draw_ms: drawMs.slice(WARMUP + 1) });
        }
      } catch (error) {
        reject(error);
      }
    };
    requestAnimationFrame(frame);
  });
}

async function ours(cloud, backend) {
  const element = canvas();
  const bench = await CloudBench.create(element, backend, cloud.positions, cloud.colors);
  try {
    const result = await run((n) => bench.draw(n * YAW_PER_FRAME, PX_POINT));
    return { renderer: "ours", backend: bench.backend(), ...result };
  } finally {
    bench.free();
    element.remove();
  }
}

async function three(cloud, matrices) {
  const element = canvas();
  const renderer = new THREE.WebGLRenderer({ canvas: element, antialias: false });
  renderer.setSize(WIDTH, HEIGHT, false);
  // The colours' bytes as they are, as ours draws them.
  renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
  renderer.setClearColor(new THREE.Color(...BACKGROUND), 1);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute("position", new THREE.BufferAttribute(cloud.positions, 3));
  geometry.setAttribute("color", new THREE.BufferAttribute(cloud.colors, 3, true));
  const material = new THREE.PointsMaterial({ size: PX_POINT, sizeAttenuation: false, vertexColors: true });
  const scene = new THREE.Scene();
  const pointsObject = new THREE.Points(geometry, material);
  // Our matrix maps depth to 0..1, three.js's culling expects -1..1: draw everything, as ours does.
  pointsObject.frustumCulled = false;
  scene.add(pointsObject);
  // Camera at the world origin, its projection our whole clip-from-world matrix.
  const camera = new THREE.Camera();
  camera.matrixAutoUpdate = false;
  try {
    const result = await run((n) => {
      camera.projectionMatrix.fromArray(matrices[n]);
      renderer.render(scene, camera);
    });
    return { renderer: "three.js", backend: "webgl2", ...result };
  } finally {
    geometry.dispose();
    material.dispose();
    renderer.dispose();
    element.remove();
  }
}

/** Our view matrices for every frame a case can draw (from a WebGL2 CloudBench, freed after). */
async function viewMatrices(cloud) {
  const element = canvas();
  const bench = await CloudBench.create(element, "webgl2", cloud.positions, cloud.colors);
  const matrices = [];
  for (let n = 0; n <= WARMUP + MAX_FRAMES; n++) matrices.push(new Float32Array(bench.view_proj(n * YAW_PER_FRAME)));
  bench.free();
  element.remove();
  return matrices;
}

async function main() {
  await init();
  const cases = [];
  for (const grid of GRIDS) {
    const cloud = points(grid);
    const matrices = await viewMatrices(cloud);
    for (const measure of [() => ours(cloud, "webgpu"), () => ours(cloud, "webgl2"), () => three(cloud, matrices)]) {
      cases.push({ points: cloud.n, ...(await measure()) });
    }
  }
  return { user_agent: navigator.userAgent, size: [WIDTH, HEIGHT], point_px: PX_POINT, warmup: WARMUP, cases };
}

main().then((result) => { window.benchResult = result; },
  (error) => { window.benchResult = { error: `${error}\n${error?.stack ?? ""}` }; });
