// Exact mode's golden check, with no Node imports so that the Chromium test runs the same module
// in the page: a fixture's outputs from the package in exact mode, and their bits against the
// native exact outputs (`NAME.exact.safetensors`, format in tests/fixtures.rs).

export const HORIZONS = [1, 7, 20, 100];

/** The named arrays of a safetensors file (F32 → Float32Array, U8 → Uint8Array). */
export function parseSafetensors(buf) {
  const n = Number(new DataView(buf.buffer, buf.byteOffset, 8).getBigUint64(0, true));
  const header = JSON.parse(new TextDecoder().decode(buf.subarray(8, 8 + n)));
  const out = {};
  for (const [name, t] of Object.entries(header)) {
    if (name === "__metadata__") continue;
    const bytes = new Uint8Array(buf.subarray(8 + n + t.data_offsets[0], 8 + n + t.data_offsets[1]));
    out[name] = t.dtype === "F32" ? new Float32Array(bytes.buffer) : bytes;
  }
  return out;
}

/**
 * Fixture outputs from `WorldModel` in exact mode (its default), keyed as the exact file keys them: `pred.K{k}`
 * and `pred.prefix` for states (Float32Array), `rgba.*` for frames (Uint8ClampedArray).
 */
export function exactOutputs(WorldModel, weights, io) {
  const model = WorldModel.fromBytes(weights);
  if (model.numerics !== "exact") throw new Error(`the package's default numerics is ${model.numerics}, not exact`);
  const kind = model.info.obsSpace.type === "pixels" ? "rgba" : "pred";
  const actions = (v) => (model.info.actionSpace.type === "discrete" ? Uint8Array.from(v) : v);
  const out = {};
  for (const k of HORIZONS) out[`${kind}.K${k}`] = model.predict(io.obs, actions(io[`actions.K${k}`]));
  out[`${kind}.prefix`] = model.predictPrefixes(io.obs, actions(io["actions.prefix"]));
  model.free();
  return out;
}

/** The first output of `got` whose bytes differ from `want`'s (same keys), or null. */
export function firstBitDifference(want, got) {
  for (const [name, g] of Object.entries(got)) {
    const w = want[name];
    if (!w) return `${name}: no exact golden`;
    const bytes = (a) => new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
    const [wb, gb] = [bytes(w), bytes(g)];
    if (wb.length !== gb.length) return `${name}: ${gb.length} bytes, want ${wb.length}`;
    const i = wb.findIndex((b, j) => b !== gb[j]);
    if (i >= 0) return `${name}: byte ${i} is ${gb[i]}, want ${wb[i]}`;
  }
  return null;
}
