// The hostile-value loop of fuzz.test.mjs, run in a worker so that the test can stop a call that
// hangs. Before each call it posts what it is about to do; after it, the outcome. A trap
// (WebAssembly.RuntimeError), a throw that is not an Error, or NaN from finite inputs is
// reported as a failure; so is a model that no longer predicts what it predicted before.
import { parentPort, workerData } from "node:worker_threads";
import { WorldModel, compareObjects } from "./setup.mjs";
import { fixture, NAMES, withMetadata } from "./fixtures.mjs";

const { cases, seed } = workerData;
let state = seed >>> 0;
/** mulberry32: a seeded uniform in [0, 1). */
function uniform() {
  state = (state + 0x6d2b79f5) >>> 0;
  let t = state;
  t = Math.imul(t ^ (t >>> 15), t | 1);
  t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
  return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
}
const int = (n) => Math.floor(uniform() * n);
const pick = (xs) => xs[int(xs.length)];

const fixtures = {};
for (const name of NAMES) fixtures[name] = await fixture(name);
const models = Object.fromEntries(NAMES.map((n) => [n, WorldModel.fromBytes(fixtures[n].weights)]));
const reference = Object.fromEntries(NAMES.map((n) => [n, call(n, "predict", [fixtures[n].io.obs, actionsOf(n, 7)])]));

function actionsOf(name, k) {
  const a = fixtures[name].io["actions.K7"];
  const step = a.length / 7;
  const out = new (a instanceof Float32Array ? Float32Array : Uint8Array)(k * step);
  for (let i = 0; i < out.length; i++) out[i] = a[i % a.length];
  return out;
}

function call(name, method, args) {
  return models[name][method](...args);
}

/** A hostile value in place of an observation or an action sequence of `name`. */
function hostile(name, kind) {
  const f = fixtures[name];
  const good = kind === "obs" ? f.io.obs : actionsOf(name, 1 + int(20));
  const K = pick([0, 1, 7, 180, 181, 1000, 1001, 16385, 1e6]);
  switch (int(16)) {
    case 0: return pick([undefined, null, 0, -1, NaN, "abc", true, {}, [], [1, 2], Symbol.iterator, () => 1, 10n]);
    case 1: return good.subarray(0, int(good.length));
    case 2: { const x = good.slice(); x[int(x.length)] = pick([NaN, Infinity, -Infinity]); return x; }
    case 3: { const x = good.slice(); x.fill(pick([3e38, -3e38, 1e7, 1e-45, -0])); return x; }
    case 4: return kind === "obs" ? new Float32Array(good.length * pick([2, 3, 4])) : actionsOf(name, Math.min(K, 200000));
    case 5: { const x = good.slice(); Object.defineProperty(x, "length", { value: pick([2 ** 31, 0, -1, 7, 1e9]) }); return x; }
    case 6: { const x = good.slice(); Object.defineProperty(x, "length", { get() { throw new Error("getter"); } }); return x; }
    case 7: return new Proxy(good, {});
    case 8: return new (pick([Int8Array, Uint16Array, Float64Array, Int32Array, BigInt64Array]))(good.length);
    case 9: { const x = good.slice(); if (x instanceof Uint8Array) x[int(x.length)] = pick([4, 5, 255]); else x[int(x.length)] = pick([2, -5, 0.5]); return x; }
    case 10: return new DataView(good.buffer);
    case 11: return good.buffer;
    case 12: { const b = new Uint8Array(good.buffer.slice(0)); return b; }
    case 13: return Object.create(Float32Array.prototype);
    case 14: return new Float32Array(0);
    default: return good;
  }
}

function sequences(name) {
  const n = pick([0, 1, 2, 5, 100, 4097, 70000]);
  // Long lists repeat one sequence (cheap to build); short ones mix in hostile items.
  const list = n > 100
    ? Array(n).fill(actionsOf(name, 1 + int(30)))
    : Array.from({ length: n }, () => (uniform() < 0.9 ? actionsOf(name, 1 + int(30)) : hostile(name, "actions")));
  if (uniform() < 0.1) Object.defineProperty(list, 0, { get() { throw new Error("item getter"); } });
  if (uniform() < 0.05) return new Proxy(list, { get(t, k) { if (k === "length") throw new Error("trap"); return t[k]; } });
  return list;
}

function finiteInputs(args) {
  return args.every((a) => !(ArrayBuffer.isView(a) && a instanceof Float32Array) || a.every(Number.isFinite));
}

const encodings = [];
for (let i = 0; i < cases; i++) {
  const name = pick(NAMES);
  const f = fixtures[name];
  let method = pick(["predict", "predict", "predictBatch", "predictPrefixes", "encode", "predictEncoded", "info", "fromBytes", "free", "encodedLength", "compareObjects"]);
  let args = [];
  switch (method) {
    case "predict": args = [uniform() < 0.3 ? hostile(name, "obs") : f.io.obs, uniform() < 0.7 ? hostile(name, "actions") : actionsOf(name, 1 + int(50))]; break;
    case "predictPrefixes": args = [uniform() < 0.3 ? hostile(name, "obs") : f.io.obs, uniform() < 0.5 ? hostile(name, "actions") : actionsOf(name, 1 + int(40))]; break;
    case "predictBatch": args = [uniform() < 0.3 ? hostile(name, "obs") : f.io.obs, uniform() < 0.8 ? sequences(name) : hostile(name, "actions")]; break;
    case "encode": args = [hostile(name, "obs")]; break;
    case "compareObjects": args = [hostile("pixel-dpwm", "obs"), fixtures["pixel-dpwm"].io.obs, pick([160, 0, -1, 2 ** 31, NaN, 1e10]), pick([160, 1, 2 ** 32, undefined])]; break;
    case "predictEncoded": args = [encodings.length && uniform() < 0.8 ? pick(encodings) : hostile(name, "obs"), uniform() < 0.5 ? sequences(name) : hostile(name, "actions")]; break;
    case "fromBytes": {
      const w = f.weights;
      const mutated = uniform() < 0.5 ? withMetadata(w, [], null, true) : w.slice();
      for (let j = int(8); j > 0; j--) mutated[int(mutated.length)] ^= 1 << int(8);
      args = [pick([mutated, mutated.subarray(0, int(mutated.length)), mutated.buffer, { length: -1 }, 5, new DataView(w.buffer)])];
      break;
    }
  }
  parentPort.postMessage({ type: "start", i, what: `${name}.${method}` });
  let outcome;
  try {
    let out;
    if (method === "info") out = models[name].info;
    else if (method === "fromBytes") { const m = WorldModel.fromBytes(...args); out = m.predict(f.io.obs, actionsOf(name, 3)); m.free(); }
    else if (method === "free") {
      const e = pick(encodings.splice(int(encodings.length), 1));
      if (e) { e.free(); try { e.free(); } catch (err) { if (!/was freed/.test(err.message)) throw err; } }
      out = undefined;
    } else if (method === "encodedLength") out = encodings.length ? pick(encodings).length : 0;
    else if (method === "compareObjects") out = compareObjects(...args);
    else {
      out = call(name, method, args);
      if (method === "encode") { encodings.push(out); if (encodings.length > 8) encodings.shift().free(); }
    }
    if (out instanceof Float32Array && finiteInputs(args) && !out.every(Number.isFinite)) {
      parentPort.postMessage({ type: "fail", i, why: `${name}.${method}: NaN or Inf from finite inputs` });
      break;
    }
    outcome = "returned";
  } catch (e) {
    // A trap, a throw of a non-Error, or a TypeError (the engine's, not the package's words).
    if (e instanceof WebAssembly.RuntimeError || e instanceof TypeError || !(e instanceof Error)) {
      parentPort.postMessage({ type: "fail", i, why: `${name}.${method}: ${e instanceof Error ? e.constructor.name : typeof e} ${e?.message ?? e}` });
      break;
    }
    outcome = "error: " + e.message.replace(/[0-9a-f]{16}/g, "#").replace(/-?\b\d[\d.]*(e[+-]?\d+)?\b/g, "N").slice(0, 60);
  }
  if (i % 25 === 0) {
    const again = call(name, "predict", [f.io.obs, actionsOf(name, 7)]);
    if (again.length !== reference[name].length || again.some((v, j) => v !== reference[name][j])) {
      parentPort.postMessage({ type: "fail", i, why: `${name}: predicts differently after case ${i}` });
      break;
    }
  }
  parentPort.postMessage({ type: "done", i, outcome, what: `${name}.${method}` });
}
parentPort.postMessage({ type: "end" });
