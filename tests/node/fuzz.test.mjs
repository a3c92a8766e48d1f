// A seeded random loop over every export with hostile values (fuzz-worker.mjs): wrong types and
// lengths, NaN/Inf and ±3e38, out-of-range actions, K from 0 to 10^6, ragged and huge batches,
// lying or throwing lengths, Proxies, freed encodings, mutated weights files. It fails on any
// trap, a TypeError (the engine's words instead of the package's), any call that runs over 5 s,
// and NaN from finite inputs; it prints the outcome counts.
// DPWM_NODE_FUZZ_CASES (default 5000) and DPWM_NODE_FUZZ_SEED (default 0) set the run.
import { test } from "node:test";
import assert from "node:assert/strict";
import { Worker } from "node:worker_threads";

const cases = Number(process.env.DPWM_NODE_FUZZ_CASES ?? 5000);
const seed = Number(process.env.DPWM_NODE_FUZZ_SEED ?? 0);
const HANG_MS = 5000;

test(`${cases} hostile calls: no trap, no hang over ${HANG_MS / 1000} s, no NaN from finite inputs`, async () => {
  const worker = new Worker(new URL("./fuzz-worker.mjs", import.meta.url), { workerData: { cases, seed } });
  const counts = new Map();
  let current = null;
  let timer = null;
  const result = await new Promise((resolve) => {
    const arm = () => {
      clearTimeout(timer);
      timer = setTimeout(() => resolve({ failure: `case ${current?.i} (${current?.what}) ran over ${HANG_MS} ms` }), HANG_MS);
    };
    arm();
    worker.on("message", (m) => {
      arm(); // each call, and the building of the next one's arguments, gets HANG_MS
      if (m.type === "start") current = m;
      if (m.type === "done") counts.set(m.outcome, (counts.get(m.outcome) ?? 0) + 1);
      if (m.type === "fail") resolve({ failure: `case ${m.i}: ${m.why}` });
      if (m.type === "end") resolve({});
    });
    worker.on("error", (e) => resolve({ failure: `case ${current?.i} (${current?.what}): the worker died: ${e}` }));
    worker.on("exit", (code) => resolve({ failure: `the worker exited (${code}) after case ${current?.i}` }));
  });
  clearTimeout(timer);
  await worker.terminate();
  const rows = [...counts].sort((a, b) => b[1] - a[1]);
  console.log(`node fuzz: ${cases} cases (seed ${seed}), outcomes:\n` + rows.map(([k, n]) => `${String(n).padStart(7)}  ${k}`).join("\n"));
  assert.equal(result.failure, undefined);
  assert.equal(rows.reduce((s, [, n]) => s + n, 0), cases);
});
