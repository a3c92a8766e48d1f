// The Pong demo: loads the npm package (./pkg, built by `make demo`), the trained weights and a
// held-out episode slice (./assets), then replays and plays the episode inside the model.
import init, { WorldModel, compareObjects, locateObjects, chaseBall, ballInFlight } from "./pkg/dpwm.js";

const $ = (id) => document.getElementById(id);
// Play draws the ball whole where the model's presence reaches this (model.ball_sharp), chosen
// with the early re-anchoring on validation starts (docs/results.md).
const SHARP = 0.3;

async function bytes(url) {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`${url}: HTTP ${res.status}`);
  return new Uint8Array(await res.arrayBuffer());
}

async function gunzip(url) {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`${url}: HTTP ${res.status}`);
  const stream = res.body.pipeThrough(new DecompressionStream("gzip"));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

/** RGB bytes → RGBA for ImageData. */
function rgba(rgb) {
  const out = new Uint8ClampedArray((rgb.length / 3) * 4);
  for (let i = 0, j = 0; i < rgb.length; i += 3, j += 4) {
    out[j] = rgb[i];
    out[j + 1] = rgb[i + 1];
    out[j + 2] = rgb[i + 2];
    out[j + 3] = 255;
  }
  return out;
}

/** Pixel MSE over H×W×3 in [0, 1], as `dpwm episode` computes it natively. */
function mse(truthRgb, predRgba) {
  let sum = 0;
  for (let i = 0, j = 0; i < truthRgb.length; i += 3, j += 4) {
    for (let c = 0; c < 3; c++) {
      const d = (truthRgb[i + c] - predRgba[j + c]) / 255;
      sum += d * d;
    }
  }
  return sum / truthRgb.length;
}

function draw(canvas, pixels, width, height) {
  canvas.getContext("2d").putImageData(new ImageData(pixels, width, height), 0, 0);
}

/**
 * Runs `step` back to back as tasks until it returns false; the returned function starts it.
 * Not tied to the display's refresh: with `requestAnimationFrame` a prediction of 20 ms waits for
 * the second vsync, which caps the rate at 30 frames/s. The browser still paints the canvases
 * and handles input between tasks.
 */
function taskLoop(step) {
  const channel = new MessageChannel();
  channel.port1.onmessage = () => {
    if (step() !== false) channel.port2.postMessage(null);
  };
  return () => channel.port2.postMessage(null);
}

/** Frames per second over the last `n` completed predictions. */
function rate(n = 30) {
  const stamps = [];
  return () => {
    stamps.push(performance.now());
    if (stamps.length > n) stamps.shift();
    return stamps.length < 2 ? 0 : ((stamps.length - 1) * 1000) / (stamps.at(-1) - stamps[0]);
  };
}

async function main() {
  await init();
  const [weights, episode, frames] = await Promise.all([
    bytes("assets/pong.safetensors"),
    fetch("assets/episode.json").then((r) => {
      if (!r.ok) throw new Error(`assets/episode.json: HTTP ${r.status}`);
      return r.json();
    }),
    gunzip("assets/frames.rgb.gz"),
  ]);
  const model = WorldModel.fromBytes(weights);
  const { height: h, width: w } = episode;
  const actions = Uint8Array.from(episode.actions);
  const n = h * w * 3;
  // A model reading several frames (info.frames) takes o_0 with the frames before it, which the
  // export puts first (episode.before of them).
  const before = episode.before ?? 0, reads = model.info.frames;
  if (reads > before + 1) throw new Error(`the model reads ${reads} frames; the episode has ${before + 1} up to o_0`);
  const frame = (t) => frames.subarray((before + t) * n, (before + t + 1) * n);
  const o0 = frame(0);
  const input0 = frames.subarray((before + 1 - reads) * n, (before + 1) * n);
  // Every prediction starts from o_0: its encoding E(o_0) is computed once.
  const s0 = model.encode(input0);
  if (reads > 1) $("reads").textContent = reads === 2 ? " (and the frame before it: this model reads two)" : ` (and the ${reads - 1} frames before it: this model reads ${reads})`;
  showMeta(model.info, episode);

  // Replay: frame t is predict(o_0, a_{0:t}). With a causal φ (the CPU recipe's) the codes of
  // every prefix come from one pass (model.encodeActions): a frame then costs g and D alone,
  // whatever its t, with the same bits.
  const causal = model.info.kind === "dpwm" && model.info.config.action_encoder.causal;
  const codes = causal ? model.encodeActions(actions) : null;
  const predictAt = (t) => (codes ? model.predictCoded(s0, codes, t) : model.predictEncoded(s0, actions.subarray(0, t)));
  const slider = $("t");
  slider.max = String(actions.length);
  const tick = rate();
  function show(t) {
    const start = performance.now();
    const pred = predictAt(t);
    const ms = performance.now() - start;
    draw($("pred"), pred, w, h);
    draw($("truth"), rgba(frame(t)), w, h);
    const err = mse(frame(t), pred);
    $("t-value").textContent = t;
    $("mse").textContent = err.toExponential(3);
    $("mse").dataset.value = String(err);
    $("copy-mse").textContent = episode.copy_mse[t - 1].toExponential(3);
    showObjects(compareObjects(pred, frame(t), h, w));
    $("ms").textContent = ms.toFixed(1);
    $("fps").textContent = tick().toFixed(1);
    document.body.dataset.shownT = String(t);
  }
  slider.addEventListener("input", () => show(Number(slider.value)));
  let playing = false;
  $("play").addEventListener("click", () => {
    playing = !playing;
    $("play").textContent = playing ? "pause" : "play";
    if (playing) replay();
  });
  const replay = taskLoop(() => {
    if (!playing) return false;
    const t = Number(slider.value) >= actions.length ? 1 : Number(slider.value) + 1;
    slider.value = String(t);
    show(t);
  });
  show(1);

  // Play: the held action is appended every frame; the model imagines from the start frame and
  // the actions since. Re-anchoring makes its own frame the start every N steps, or already after
  // `early` where its last two frames show the ball in flight (away from the walls, where they
  // give its velocity; docs/results.md). Play has its own model, which can draw its ball whole
  // (setBallSharp) where the replay draws what the squared error prefers.
  // `recent`: the last `reads` frames (RGBA), the input a re-anchoring encodes.
  const player = WorldModel.fromBytes(weights);
  const hasBall = Boolean(model.info.config.ball);
  $("game-sharp").disabled = !hasBall;
  const first = () => Array.from({ length: reads }, (_, i) => rgba(input0.subarray(i * n, (i + 1) * n)));
  let played = [], start = null, s1 = null, anchored = 0, steps = 0, recent = first();
  // The ball the imagined frames show: where, and for how many steps in a row it has moved.
  // `level`: moves in a row along one row (a flat ball; true Pong's keeps its row for one
  // crossing at most, ~30 steps), `flat` the most of them.
  let ball = null, moving = 0, longest = 0, level = 0, flat = 0;
  let held = 0, running = false;
  const gameTick = rate();
  const limit = model.info.maxHorizon;
  const keys = { ArrowUp: 2, ArrowDown: 3, " ": 1 };
  document.addEventListener("keydown", (e) => {
    if (e.key in keys) { held = keys[e.key]; e.preventDefault(); }
  });
  document.addEventListener("keyup", (e) => { if (keys[e.key] === held) held = 0; });
  for (const b of document.querySelectorAll("button[data-action]")) {
    const a = Number(b.dataset.action);
    b.addEventListener("pointerdown", () => { held = a; b.classList.add("held"); });
    for (const ev of ["pointerup", "pointerleave"]) {
      b.addEventListener(ev, () => { if (held === a) held = 0; b.classList.remove("held"); });
    }
  }
  const anchorEvery = () => ($("game-mode").value === "anchor" ? Math.min(Math.max(1, Number($("game-n").value) || 1), limit) : limit);
  const early = () => ($("game-mode").value === "anchor" ? Math.max(0, Math.floor(Number($("game-early").value) || 0)) : 0);
  const flying = () => recent.slice(-2).every((f) => ballInFlight(f, h, w));
  function describeMode() {
    const e = early() ? `, or after ${early()} with the ball in flight` : "";
    $("game-running").textContent = $("game-mode").value === "anchor"
      ? `re-anchored every ${anchorEvery()} steps${e} (${anchored} anchors so far)`
      : `one pass from the real o₀ (restarts after ${limit} steps)`;
    document.body.dataset.gameAnchors = String(anchored);
  }
  function reset() {
    if (hasBall) player.setBallSharp($("game-sharp").checked ? SHARP : 0);
    if (start && start !== s1) start.free();
    s1?.free();
    // The real o_0 as play's model encodes it (an encoding is its model's own).
    s1 = player.encode(input0);
    played = [];
    start = s1;
    anchored = steps = moving = longest = level = flat = 0;
    recent = first();
    ball = locateObjects(recent[reads - 1], h, w).ball;
    showBall();
    $("game-t").textContent = "0";
    draw($("dream"), rgba(o0), w, h);
    describeMode();
  }
  const game = taskLoop(() => {
    if (!running) return false;
    if (played.length >= anchorEvery() || (early() && played.length >= early() && flying())) {
      if ($("game-mode").value === "anchor") {
        // The last imagined frames become the start: encoded once, as o_0 is.
        const input = new Uint8ClampedArray(reads * h * w * 4);
        recent.forEach((f, i) => input.set(f, i * f.length));
        const next = player.encode(input);
        if (start !== s1) start.free();
        start = next;
        anchored++;
      } else {
        start = s1;
        steps = 0;
      }
      played = [];
    }
    played.push($("game-auto").checked ? chaseBall(recent[reads - 1], h, w) : held);
    steps++;
    const t0 = performance.now();
    const pred = player.predictEncoded(start, Uint8Array.from(played));
    $("game-ms").textContent = (performance.now() - t0).toFixed(1);
    recent = [...recent.slice(1), pred];
    draw($("dream"), pred, w, h);
    const now = locateObjects(pred, h, w).ball;
    moving = now && ball && (now[0] !== ball[0] || now[1] !== ball[1]) ? moving + 1 : 0;
    longest = Math.max(longest, moving);
    level = now && ball && now[0] === ball[0] && now[1] !== ball[1] ? level + 1 : 0;
    flat = Math.max(flat, level);
    ball = now;
    showBall();
    $("game-t").textContent = steps;
    $("game-fps").textContent = gameTick().toFixed(1);
    describeMode();
  });
  function showBall() {
    $("game-ball").textContent = ball
      ? `at row ${ball[0].toFixed(1)}, column ${ball[1].toFixed(1)} (moving for ${moving} steps)`
      : "not drawn";
    $("game-ball-longest").textContent = longest;
    $("game-ball-flat").textContent = flat;
    document.body.dataset.gameBallFlat = String(flat);
    document.body.dataset.gameBall = JSON.stringify(ball);
    document.body.dataset.gameBallLongest = String(longest);
  }
  for (const id of ["game-mode", "game-n", "game-early", "game-sharp"]) $(id).addEventListener("change", reset);
  $("game-toggle").addEventListener("click", () => {
    running = !running;
    $("game-toggle").textContent = running ? "pause" : "start";
    if (running) game();
  });
  $("game-reset").addEventListener("click", reset);
  reset();

  for (const id of ["replay", "game", "about"]) $(id).hidden = false;
  $("status").textContent = "Model loaded.";
  document.body.dataset.ready = "true";
}

/** Pong's objects in the prediction against the truth (`dpwm::objects`, the same code as native). */
function showObjects(o) {
  const px = (v) => (v === null ? "–" : v.toFixed(1));
  $("agent-dy").textContent = px(o.agentDy);
  $("agent-iou").textContent = o.agentIou === null ? "–" : o.agentIou.toFixed(2);
  $("opponent-dy").textContent = px(o.opponentDy);
  $("ball").textContent = o.ball === null ? "not in play" : o.ball < 0 ? "not drawn" : `${o.ball.toFixed(1)} px off`;
  document.body.dataset.objects = JSON.stringify(o);
}

// `model.skip` (docs/results-history.md, "A skip path"): D also reads E's features after block `skip`, at that size.
function skipPath(config) {
  const l = config.skip ?? 0, obs = config.obs;
  return l ? `from E's block ${l} (${obs.height >> l}×${obs.width >> l})` : "none";
}

function showMeta(info, episode) {
  const rows = {
    kind: info.kind,
    environment: info.env,
    parameters: `${(info.parameters / 1e6).toFixed(2)} M`,
    "frames it reads": info.frames,
    "skip path E → D": skipPath(info.config),
    "ball head (draws the ball it guesses)": info.config.ball
      ? (info.config.ball_track ? `yes, reading the ball's course in the two frames${info.config.ball_bounce ? " (its straight line turned at the walls and the paddles)" : ""}${info.config.ball_serve ? ", served from the centre when none is shown" : ""}` : "yes")
      : "no",
    "K_max (training)": info.kMax,
    "training steps": info.provenance.steps,
    "longest query": `${info.maxHorizon} actions`,
    episode: `${episode.source}, steps ${episode.start}…${episode.start + episode.actions.length} (held out)`,
  };
  $("meta").replaceChildren(
    ...Object.entries(rows).flatMap(([k, v]) => {
      const dt = document.createElement("dt");
      const dd = document.createElement("dd");
      dt.textContent = k;
      dd.textContent = String(v);
      return [dt, dd];
    }),
  );
}

main().catch((e) => {
  $("status").textContent = `Could not load the model: ${e.message}`;
  $("status").className = "error";
  document.body.dataset.ready = "error";
  console.error(e);
});
