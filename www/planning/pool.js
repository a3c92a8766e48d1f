// Web Workers that predict a planner's candidate plans in parallel: each worker (worker.js) holds
// its own model instance, a decision's plans are split into one chunk per worker, and the
// planner (propose / tell / finish) scores and refits on the main thread. Messages carry copies:
// no SharedArrayBuffer, so no cross-origin isolation is needed. A prediction has the same bits
// alone or in any batch (in wasm every product adds in order of k, in either numerics), so the
// pooled decisions are the one-thread decisions bit for bit.

export class Pool {
  /** `n` workers, each loading the weights at `weightsUrl` and predicting in `numerics`. */
  static async create(n, weightsUrl, numerics = "exact") {
    const workers = Array.from({ length: n }, () => new Worker(new URL("./worker.js", import.meta.url), { type: "module" }));
    await Promise.all(workers.map((w) => new Promise((resolve, reject) => {
      w.onmessage = ({ data }) => (data.ready ? resolve() : reject(new Error(`worker: ${data.error}`)));
      w.onerror = (e) => reject(new Error(`worker: ${e.message}`));
      w.postMessage({ weights: new URL(weightsUrl, location.href).href, numerics });
    })));
    return new Pool(workers);
  }

  constructor(workers) {
    this.workers = workers;
    this.next = 0;
    this.waiting = new Map();
    for (const w of workers) {
      w.onmessage = ({ data }) => {
        const { resolve, reject } = this.waiting.get(data.id);
        this.waiting.delete(data.id);
        data.error ? reject(new Error(data.error)) : resolve(data.out);
      };
    }
  }

  /** The states of `plans` at `horizons` from `state`, plan by plan, as one model would give them. */
  async predict(state, plans, horizons) {
    const n = this.workers.length, per = Math.ceil(plans.length / n);
    const parts = await Promise.all(this.workers.map((w, i) => {
      const chunk = plans.slice(i * per, (i + 1) * per);
      if (chunk.length === 0) return new Float32Array(0);
      const id = this.next++;
      return new Promise((resolve, reject) => {
        this.waiting.set(id, { resolve, reject });
        w.postMessage({ id, state, plans: chunk, horizons });
      });
    }));
    const out = new Float32Array(parts.reduce((k, p) => k + p.length, 0));
    let at = 0;
    for (const p of parts) (out.set(p, at), (at += p.length));
    return out;
  }

  terminate() {
    for (const w of this.workers) w.terminate();
  }
}

/** One decision of `planner` with its plans predicted by `pool`. */
export async function decideWithPool(planner, pool, state) {
  const horizons = planner.horizons;
  for (let i = 0; i < planner.settings.iterations; i++) {
    const plans = planner.propose();
    planner.tell(await pool.predict(state, plans, horizons));
  }
  return planner.finish();
}
