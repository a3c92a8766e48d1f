// The golden fixtures of tests/golden/ (format: tests/fixtures.rs), read from JS, and the same
// agreement rules as the Rust tests.
import { readFile } from "node:fs/promises";
import { HORIZONS, parseSafetensors } from "./exact.mjs";

export { HORIZONS, parseSafetensors };
export const NAMES = ["state-dpwm", "pixel-dpwm", "adm", "one-step", "mosim", "two-frame-dpwm", "skip-dpwm", "recipe-dpwm", "recipe-pixel-dpwm", "ball-dpwm", "track-dpwm"];
const goldenDir = new URL("../golden/", import.meta.url);

/**
 * Fixture `name` of `dir` (a file URL ending in "/"; tests/golden/ by default): `weights`, `io`
 * and, where the fixture has them, its `exact` outputs.
 */
export async function fixture(name, dir = goldenDir) {
  const read = (suffix) => readFile(new URL(`${name}${suffix}`, dir));
  const weights = new Uint8Array(await read(".safetensors"));
  const io = parseSafetensors(await read(".io.safetensors"));
  const exact = await read(".exact.safetensors").then(parseSafetensors, () => null);
  return { weights, io, exact };
}

/** As `tolerance` in tests/fixtures.rs: 1e-6 for DPWM (1e-5 for track-dpwm), 1e-6 per step for rollout models. */
export function tolerance(name, steps) {
  if (name === "track-dpwm") return 1e-5;
  return name.endsWith("dpwm") ? 1e-6 : 1e-6 * steps;
}

/** Largest |a − b| / max(1, |a|), `a` the native reference. */
export function scaledDiff(a, b) {
  if (a.length !== b.length) throw new Error(`lengths ${a.length} ≠ ${b.length}`);
  let worst = 0;
  for (let i = 0; i < a.length; i++) worst = Math.max(worst, Math.abs(a[i] - b[i]) / Math.max(1, Math.abs(a[i])));
  return worst;
}

/** As `frame_flips` in tests/fixtures.rs: bytes may differ only by one, at a rounding edge. */
export const EDGE = 1e-3;
export function frameFlips(chw, native, other, plane) {
  if (native.length !== other.length) throw new Error(`frame lengths ${native.length} ≠ ${other.length}`);
  let flips = 0;
  for (let j = 0; j < native.length; j++) {
    if (native[j] === other[j]) continue;
    const pixel = Math.floor(j / 4), c = j % 4;
    const frame = Math.floor(pixel / plane), i = pixel % plane;
    // Math.fround: the same float32 product the Rust check computes.
    const v = Math.fround(255 * chw[frame * 3 * plane + c * plane + i]);
    const edge = Math.abs(v - Math.floor(v) - 0.5);
    if (c === 3 || Math.abs(native[j] - other[j]) !== 1 || edge > EDGE) {
      throw new Error(`byte ${j}: native ${native[j]}, wasm ${other[j]} (255·v = ${v})`);
    }
    flips++;
  }
  return flips;
}

/**
 * A weights file with the metadata's value at `path` (keys from the root of the `dpwm` JSON)
 * set to `value` (an empty path changes nothing), and with `flip`, the lowest bit of the first
 * tensor's first value flipped (other weights, the same metadata).
 */
export function withMetadata(buf, path, value, flip = false) {
  const n = Number(new DataView(buf.buffer, buf.byteOffset, 8).getBigUint64(0, true));
  const header = JSON.parse(new TextDecoder().decode(buf.subarray(8, 8 + n)));
  const meta = JSON.parse(header.__metadata__.dpwm);
  if (path.length > 0) {
    let o = meta;
    for (const k of path.slice(0, -1)) o = o[k];
    o[path.at(-1)] = value;
  }
  header.__metadata__.dpwm = JSON.stringify(meta);
  let json = JSON.stringify(header);
  json += " ".repeat((8 - (json.length % 8)) % 8);
  const head = new TextEncoder().encode(json);
  const data = new Uint8Array(buf.subarray(8 + n));
  if (flip) {
    const first = Object.entries(header).filter(([k]) => k !== "__metadata__").sort((a, b) => a[1].data_offsets[0] - b[1].data_offsets[0])[0][1];
    data[first.data_offsets[0]] ^= 1;
  }
  const out = new Uint8Array(8 + head.length + data.length);
  new DataView(out.buffer).setBigUint64(0, BigInt(head.length), true);
  out.set(head, 8);
  out.set(data, 8 + head.length);
  return out;
}


/** The fixture's action array as the JS API takes it for this model. */
export function actionsFor(model, values) {
  return model.info.actionSpace.type === "discrete" ? Uint8Array.from(values) : values;
}

/**
 * Recomputes fixture `name` (`{ weights, io }`) with the package's `WorldModel` in fast mode
 * (exact mode has its own check, `exact.mjs`) and asserts the
 * agreement rules of tests/fixtures.rs: floats within `tolerance`, frames equal up to
 * rounding-edge flips (`tol(name, steps)`: `tolerance` unless given). Returns the largest scaled
 * difference and the bytes flipped.
 */
export function checkFixture(WorldModel, name, { weights, io }, tol = tolerance) {
  const model = WorldModel.fromBytes(weights);
  model.setNumerics("fast");
  const space = model.info.obsSpace;
  const plane = space.type === "pixels" ? space.height * space.width : 0;
  const compare = (key, out, steps) => {
    if (plane) return { flips: frameFlips(io[`pred.${key}`], io[`rgba.${key}`], out, plane), diff: 0 };
    const diff = scaledDiff(io[`pred.${key}`], out);
    if (!(diff <= tol(name, steps))) throw new Error(`${name} ${key}: Node differs from native by ${diff}`);
    return { flips: 0, diff };
  };
  let worst = 0, flips = 0;
  for (const k of HORIZONS) {
    const out = model.predict(io.obs, actionsFor(model, io[`actions.K${k}`]));
    if (!(plane ? out instanceof Uint8ClampedArray : out instanceof Float32Array)) throw new Error(`${name}: wrong output type`);
    const r = compare(`K${k}`, out, k);
    worst = Math.max(worst, r.diff);
    flips += r.flips;
  }
  const prefix = actionsFor(model, io["actions.prefix"]);
  const steps = io["actions.prefix"].length / io["actions.K1"].length;
  const r = compare("prefix", model.predictPrefixes(io.obs, prefix), steps);
  model.free();
  return { worst: Math.max(worst, r.diff), flips: flips + r.flips };
}
