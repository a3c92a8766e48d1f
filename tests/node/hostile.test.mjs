// The hostile inputs of issue 25, one by one: each is refused with a message that names it, or
// answered correctly; none traps, hangs, leaks the model's borrow or returns NaN.
import { test } from "node:test";
import assert from "node:assert/strict";
import { memory, WorldModel } from "./setup.mjs";
import { fixture, withMetadata } from "./fixtures.mjs";

const state = await fixture("state-dpwm");
const pixel = await fixture("pixel-dpwm");
const mosim = await fixture("mosim");
const adm = await fixture("adm");
const model = WorldModel.fromBytes(state.weights);
const pong = WorldModel.fromBytes(pixel.weights);
const obs = state.io.obs;
const a7 = state.io["actions.K7"];
const frame = pixel.io.obs;

function rejects(f, pattern) {
  assert.throws(f, (e) => {
    assert.ok(e instanceof Error && !(e instanceof WebAssembly.RuntimeError), `${e}`);
    assert.match(e.message, pattern);
    return true;
  });
}

test("metadata values that used to trap or hang are refused by name", () => {
  const cases = [
    [pixel, ["config", "pixel_codec", "groups"], 0, /pixel_codec.groups = 0 is outside 1..=64/],
    [adm, ["config", "res_blocks"], 2147483648, /res_blocks = 2147483648 is outside 0..=64/],
    [mosim, ["config", "substeps"], 1e9, /substeps = 1000000000 is outside 1..=64/],
    [mosim, ["config", "dt"], 1e30, /dt = 1e30 is outside 1e-6..=1.0/],
    [state, ["config", "action_encoder", "rope_theta"], 0, /rope_theta = 0.0 is outside 1.0..=1000000000.0/],
  ];
  for (const [f, path, value, pattern] of cases) {
    rejects(() => WorldModel.fromBytes(withMetadata(f.weights, path, value)), pattern);
  }
});

test("fromBytes: anything but bytes is named; an ArrayBuffer is read", () => {
  const expected = (what) => new RegExp(`fromBytes: expected the weights file's bytes as a Uint8Array or an ArrayBuffer, got ${what}`);
  rejects(() => WorldModel.fromBytes({ length: -1 }), expected("an object"));
  rejects(() => WorldModel.fromBytes({}), expected("an object"));
  rejects(() => WorldModel.fromBytes(5), expected("the number 5"));
  rejects(() => WorldModel.fromBytes(new DataView(state.weights.buffer)), expected("a DataView"));
  rejects(() => WorldModel.fromBytes(undefined), expected("undefined"));
  const w = state.weights;
  const buffer = w.buffer.slice(w.byteOffset, w.byteOffset + w.byteLength);
  assert.deepEqual(WorldModel.fromBytes(buffer).predict(obs, a7), model.predict(obs, a7));
});

test("typed arrays are read through their real length, whatever their length property says", () => {
  const expected = model.predict(obs, a7);
  for (const claimed of [2 ** 31, 6, 0, -1]) {
    const lying = Float32Array.from(a7);
    Object.defineProperty(lying, "length", { value: claimed });
    assert.deepEqual(model.predict(obs, lying), expected, `length ${claimed}`);
  }
  const throwing = Float32Array.from(a7);
  Object.defineProperty(throwing, "length", { get() { throw new Error("boom"); } });
  assert.deepEqual(model.predict(obs, throwing), expected);
  rejects(() => model.predict(obs, new Proxy(a7, {})), /actions: expected a Float32Array .* got an object \(not a genuine typed array or Array\)/);
});

test("a throwing getter is an error, and the model stays usable and freeable", () => {
  const m = WorldModel.fromBytes(state.weights);
  const seqs = [a7, a7];
  Object.defineProperty(seqs, 1, { get() { throw new Error("boom"); } });
  rejects(() => m.predictBatch(obs, seqs), /sequences: reading it threw 'boom'/);
  const proxy = new Proxy([a7], { get() { throw new Error("trap"); } });
  rejects(() => m.predictBatch(obs, proxy), /sequences: reading it threw 'trap'/);
  assert.deepEqual(m.predict(obs, a7), model.predict(obs, a7));
  m.free();
});

test("errors keep nothing: 300 throwing getters and refused calls leave wasm memory as it was", () => {
  const seqs = Array(64).fill(a7);
  Object.defineProperty(seqs, 63, { get() { throw new Error("boom"); } });
  const calls = () => {
    for (let i = 0; i < 100; i++) {
      assert.throws(() => model.predictBatch(obs, seqs));
      assert.throws(() => model.predictBatch(obs, [a7, a7, new Float32Array([NaN, ...a7.subarray(1)])]));
      assert.throws(() => pong.predictBatch(frame, Array(300).fill(new Uint8Array(1))));
    }
  };
  calls();
  const before = memory.buffer.byteLength;
  calls();
  calls();
  assert.equal(memory.buffer.byteLength, before);
});

test("huge requests are refused at once, naming the limit", () => {
  const t0 = performance.now();
  rejects(() => model.predictBatch(obs, Array(1e6).fill(a7)), /sequences: 1000000 elements are more than the 4096 one call may take; split the call/);
  rejects(() => model.predictBatch(obs, Array(4097).fill(a7.subarray(0, 6))), /sequences: 4097 elements are more than the 4096 one call may take; split the call/);
  rejects(() => model.predictBatch(obs, Array(3000).fill(a7)), /action steps \(sequences × K\): 16387 is more than the 16384 one call may ask for/);
  rejects(() => pong.predictPrefixes(frame, new Uint8Array(1000)), /action steps \(sequences × longest K\): 500500 is more than the 16384/);
  rejects(() => pong.predictBatch(frame, Array(300).fill(new Uint8Array(1))), /predicted observation values: 23040000 is more than the 16777216/);
  assert.ok(performance.now() - t0 < 2000, `${performance.now() - t0} ms`);
});

test("finite inputs never give NaN: a zero quaternion, values near ±3e38", () => {
  const humanoid = WorldModel.fromBytes(mosim.weights); // humanoid-walk: a free joint
  const zero = humanoid.predict(new Float32Array(mosim.io.obs.length), mosim.io["actions.K7"]);
  assert.ok(zero.every(Number.isFinite), `${zero}`);
  rejects(() => model.predict(new Float32Array(18).fill(3e38), a7), /observations: value 3e38 at index 0 is outside -1e6..=1e6/);
  rejects(() => model.predict(obs, new Float32Array(42).fill(-3e38)), /action sequence 0: value -3e38 at index 0 is outside -1e6..=1e6/);
});

test("encodings are tied to the exact weights, not to metadata", () => {
  // Same metadata, other weights: a tensor's bytes changed.
  const other = WorldModel.fromBytes(withMetadata(state.weights, [], null, true));
  assert.deepEqual(other.info, model.info);
  rejects(() => other.predictEncoded(model.encode(obs), a7), /encoded by another model \(dpwm cheetah-run, seed 0, 0 steps, weights ([0-9a-f]{16})\), not this one \(dpwm cheetah-run, seed 0, 0 steps, weights (?!\1)[0-9a-f]{16}\)/);
});

test("predictBatch with the wrong number of observations says so in its words", () => {
  const two = Float32Array.from([...obs, ...obs]);
  rejects(() => model.predictBatch(two, [a7, a7, a7]), /^observations: expected 1 \(shared\) or one per action sequence \(3\), got 2$/);
});

test("pixel models take several frames back to back", () => {
  const two = new Uint8Array(2 * frame.length);
  two.set(frame);
  two.set(frame, frame.length);
  assert.equal(pong.encode(two).length, 2);
  const seq = Uint8Array.from(pixel.io["actions.K7"]);
  const both = pong.predictBatch(two, [seq, seq]);
  const one = pong.predict(frame, seq);
  assert.deepEqual(both.subarray(0, one.length), one);
  assert.deepEqual(both.subarray(one.length), one);
});
