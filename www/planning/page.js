// The planning page: MuJoCo's cheetah (physics.js) driven by the control loop of loop.js, drawn
// from the side with the model's predicted bodies as ghosts. The simulation runs at the
// planner's pace: one physics step per decision.
import init, * as pkg from "../pkg/dpwm.js";
import loadMujoco from "./node_modules/@mujoco/mujoco/mujoco.js";
import { Cheetah, CHEETAH_FILES } from "./physics.js";
import { Episode, MODES, SETTINGS } from "./loop.js";
import { Pool, decideWithPool } from "./pool.js";

const $ = (id) => document.getElementById(id);
const status = (text, error = false) => Object.assign($("status"), { textContent: text, className: error ? "error" : "" });
const query = new URLSearchParams(location.search);
// An episode's steps: cheetah-run's 1000, or `?steps=N`.
const STEPS = Number(query.get("steps") ?? 1000);
const GHOSTS = [5, 15];
// Plans predicted on one Web Worker per core (at most 4), or on `?workers=N` (0: the page's thread).
const WORKERS = Number(query.get("workers") ?? Math.min(4, navigator.hardwareConcurrency || 1));
// The models' numerics: fast (multiply-adds where the engine has relaxed SIMD), as `dpwm plan`
// runs natively, or `?numerics=exact` (the package's default: the same bits on every target).
const NUMERICS = query.get("numerics") ?? "fast";
// The planner's settings: the page's (loop.js: the planner's defaults), or `?samples=N` plans per
// iteration instead of 64.
const PLANNER = query.has("samples") ? { ...SETTINGS, samples: Number(query.get("samples")) } : SETTINGS;

async function bytes(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: ${r.status} ${r.statusText}`);
  return new Uint8Array(await r.arrayBuffer());
}

/** Side view (x right, z up) of every capsule and sphere of `data`, camera on the torso; in
 * the geoms' material colours, or in `color`. */
function draw(ctx, cheetah, data, alpha, camX, color = null) {
  const { model } = cheetah;
  const scale = 150, [w, h] = [ctx.canvas.width, ctx.canvas.height], ground = h - 40;
  const X = (x) => w / 2 + (x - camX) * scale, Z = (z) => ground - z * scale;
  ctx.globalAlpha = alpha;
  for (let g = 0; g < model.ngeom; g++) {
    const type = model.geom_type[g]; // 2 sphere, 3 capsule (mjtGeom)
    if (type !== 2 && type !== 3) continue;
    const [px, , pz] = data.geom_xpos.subarray(3 * g, 3 * g + 3);
    const m = data.geom_xmat.subarray(9 * g, 9 * g + 9);
    const [r, half] = [model.geom_size[3 * g], type === 3 ? model.geom_size[3 * g + 1] : 0];
    const [ax, az] = [m[2], m[8]]; // the geom's z axis, in world x and z
    const mat = model.geom_matid[g];
    const rgba = mat >= 0 ? model.mat_rgba.subarray(4 * mat, 4 * mat + 3) : model.geom_rgba.subarray(4 * g, 4 * g + 3);
    ctx.strokeStyle = color ?? `rgb(${Array.from(rgba, (v) => Math.round(255 * v)).join(",")})`;
    ctx.lineWidth = Math.max(2, 2 * r * scale);
    ctx.lineCap = "round";
    ctx.beginPath();
    ctx.moveTo(X(px - ax * half), Z(pz - az * half));
    ctx.lineTo(X(px + ax * half + 1e-4), Z(pz + az * half));
    ctx.stroke();
  }
  ctx.globalAlpha = 1;
}

function drawScene(ctx, cheetah, ghosts, ghostData) {
  const camX = cheetah.data.qpos[0];
  const [w, h] = [ctx.canvas.width, ctx.canvas.height];
  ctx.fillStyle = "#f4f7fb";
  ctx.fillRect(0, 0, w, h);
  ctx.strokeStyle = "#8899aa";
  ctx.lineWidth = 1;
  for (let m = Math.floor(camX - 4); m <= camX + 4; m++) {
    const x = w / 2 + (m - camX) * 150;
    ctx.beginPath();
    ctx.moveTo(x, h - 40);
    ctx.lineTo(x, h - 30);
    ctx.stroke();
    ctx.fillStyle = "#667";
    ctx.fillText(`${m} m`, x + 3, h - 18);
  }
  ctx.beginPath();
  ctx.moveTo(0, h - 40);
  ctx.lineTo(w, h - 40);
  ctx.stroke();
  for (const [i, qpos] of ghosts.entries()) {
    ghostData.qpos.set(qpos.subarray(0, cheetah.nq));
    cheetah.mujoco.mj_kinematics(cheetah.model, ghostData);
    draw(ctx, cheetah, ghostData, 0.45 - 0.15 * i, camX, "#2b6cb0");
  }
  draw(ctx, cheetah, cheetah.data, 1, camX);
}

async function main() {
  await init();
  const mujoco = await loadMujoco();
  const files = Object.fromEntries(await Promise.all(CHEETAH_FILES.map(async (f) => [f, await (await fetch(`../assets/cheetah/${f}`)).text()])));
  const models = {};
  for (const name of ["dpwm", "one-step", "adm-k3"]) {
    models[name] = pkg.WorldModel.fromBytes(await bytes(`../assets/planning/${name}.safetensors`));
    models[name].setNumerics(NUMERICS);
  }
  const cheetah = new Cheetah(mujoco, files);
  const ghostData = new mujoco.MjData(cheetah.model);
  const ctx = $("view").getContext("2d");
  ctx.font = "12px system-ui";
  for (const [key, label] of Object.entries(MODES)) $("mode").append(new Option(label, key));
  $("steps").textContent = STEPS;
  for (const n of [0, 1, 2, 4]) $("workers").append(new Option(n ? `${n} Web Worker${n > 1 ? "s" : ""}` : "the page's thread", n));
  $("workers").value = String(WORKERS);
  // Each start takes the next seed (the start state and the planner's stream), from `?seed=N`.
  let episode = null, pool = null, running = true, seed = Number(query.get("seed") ?? 0), starting = null, stepping = null;
  const start = async () => {
    const mode = $("mode").value, workers = Number($("workers").value);
    running = false;
    await stepping?.catch(() => {});
    episode?.free();
    pool?.terminate();
    pool = null;
    episode = new Episode({ cheetah, dpwm: pkg, model: models[mode] ?? null, mode, seed: seed++, settings: PLANNER });
    const p = episode.planner?.settings;
    if (p) $("settings").textContent = `${p.samples} plans × ${p.iterations} iterations of ${p.horizon} steps`;
    if (workers > 0 && mode in models) {
      status(`${MODES[mode]}: starting ${workers} Web Worker${workers > 1 ? "s" : ""}…`);
      pool = await Pool.create(workers, `../assets/planning/${mode}.safetensors`, NUMERICS);
    }
    status(`${MODES[mode]}${pool ? `, plans predicted on ${workers} Web Worker${workers > 1 ? "s" : ""}` : ""}: running`);
    running = $("run").textContent === "Pause";
  };
  $("mode").onchange = () => (starting = start());
  $("workers").onchange = () => (starting = start());
  $("restart").onclick = () => (starting = start());
  $("run").onclick = () => {
    running = !running;
    $("run").textContent = running ? "Pause" : "Run";
  };
  starting = start();
  await starting;
  // For tests/browser/planning.test.mjs.
  window.planning = { episode: () => episode, cheetah, workers: () => pool?.workers.length ?? 0, numerics: NUMERICS };
  document.body.dataset.ready = "true";
  // Drawn once per step (the ghosts cost a prediction); idle, the loop only looks every 100 ms.
  let drawn = null;
  const tick = async () => {
    const stepped = running && episode.t < STEPS;
    if (stepped) {
      stepping = (async () => (pool ? episode.stepPooled(pool, decideWithPool) : episode.step()))();
      try {
        await stepping;
      } catch (e) {
        running = false;
        status(`error: ${e.message}`, true);
      }
      const rate = episode.decisionsPerSecond;
      $("step").textContent = episode.t;
      $("return").textContent = episode.ret.toFixed(1);
      $("rate").textContent = rate ? rate.toFixed(1) : "–";
      $("pace").textContent = rate && rate < 100
        ? `planning is ${(100 / rate).toFixed(1)}× slower than real time (100 steps/s): the simulation waits for it`
        : "";
      if (episode.t === STEPS) status(`${MODES[episode.mode]}: episode over, return ${episode.ret.toFixed(1)}`);
    }
    if (drawn?.episode !== episode || drawn.t !== episode.t) {
      drawScene(ctx, cheetah, episode.planner ? episode.predicted(GHOSTS) : [], ghostData);
      drawn = { episode, t: episode.t };
    }
    setTimeout(tick, stepped ? 0 : 100);
  };
  tick();
}

main().catch((e) => {
  status(`error: ${e.message}`, true);
  document.body.dataset.ready = "false";
});
