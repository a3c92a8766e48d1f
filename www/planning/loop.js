// The planning page's control loop, the same module in the page and in Node
// (tests/node/planning-page.test.mjs): an episode of cheetah-run in MuJoCo (physics.js), every
// action chosen by MPC over a world model (the package's Planner, the same Rust code as
// `dpwm plan`), by the same MPPI over the true physics (MuJoCo rollouts of every plan), or drawn
// at random; dm_control's reward (the package's taskReward) on each state.

/**
 * The page's planner settings, for every planning mode: the planner's defaults (docs/planning.md:
 * 64 plans × 2 iterations of 15 steps), which decide ≥ 10 times a second on 2 Web Workers.
 */
export const SETTINGS = {};

/** How actions are chosen: MPC over a learned model, or uniform at random. */
export const MODES = {
  dpwm: "MPC over DPWM (cpu recipe, K_max 16)",
  "one-step": "MPC over the one-step MLP",
  "adm-k3": "MPC over ADM (K = 3)",
  physics: "MPPI over the true physics (MuJoCo rollouts)",
  random: "uniform random actions",
};

/**
 * The true physics as the planner's dynamics: each plan rolled out in MuJoCo (its own MjData)
 * from the state, the states at `horizons` steps back to back, plan by plan.
 */
export function physicsRollout(cheetah) {
  const { mujoco, model, nq, nv, nu } = cheetah;
  const data = new mujoco.MjData(model);
  const rollout = (state, plans, horizons) => {
    const out = new Float32Array(plans.length * horizons.length * (nq + nv));
    let o = 0;
    for (const plan of plans) {
      data.qpos.set(state.subarray(0, nq));
      data.qvel.set(state.subarray(nq));
      let t = 0;
      for (const h of horizons) {
        for (; t < h; t++) {
          const ctrl = data.ctrl;
          for (let i = 0; i < nu; i++) ctrl[i] = plan[t * nu + i];
          mujoco.mj_step(model, data);
        }
        out.set(data.qpos, o);
        out.set(data.qvel, o + nq);
        o += nq + nv;
      }
    }
    return out;
  };
  return { rollout, free: () => data.delete() };
}

/** A seeded uniform stream in [0, 1) (mulberry32): the same seed, the same episode. */
function uniform(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = Math.imul(a ^ (a >>> 15), 1 | a);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

export class Episode {
  /**
   * `cheetah`: a physics.js Cheetah; `dpwm`: the package's module (`Planner`, `taskReward`);
   * `model`: the WorldModel to plan with (unused in random mode); `settings`: the planner's
   * (default: the page's, `SETTINGS`).
   */
  constructor({ cheetah, dpwm, model, mode, seed = 0, settings = SETTINGS }) {
    if (!(mode in MODES)) throw new Error(`planning: unknown mode '${mode}' (${Object.keys(MODES).join(", ")})`);
    Object.assign(this, { cheetah, dpwm, model, mode });
    this.random = uniform(seed);
    const s = { ...settings, seed };
    this.physics = mode === "physics" ? physicsRollout(cheetah) : null;
    this.planner = mode === "random" ? null
      : this.physics ? dpwm.Planner.forTask("cheetah-run", s) : new dpwm.Planner(model, s);
    this.reset();
  }

  /** dm_control's start: limited joints uniform in their range, then 200 steps at rest. */
  reset() {
    this.cheetah.reset();
    const { model, data } = this.cheetah;
    for (let j = 0; j < model.njnt; j++) {
      if (!model.jnt_limited[j]) continue;
      const [lo, hi] = [model.jnt_range[2 * j], model.jnt_range[2 * j + 1]];
      data.qpos[model.jnt_qposadr[j]] = lo + (hi - lo) * this.random();
    }
    const rest = new Float64Array(this.cheetah.nu);
    for (let i = 0; i < 200; i++) this.cheetah.step(rest);
    this.planner?.reset();
    Object.assign(this, { t: 0, ret: 0, planSeconds: 0, decisions: 0, plan: null });
  }

  /** One control step: choose the action, step the physics, score the new state. */
  step() {
    const state = Float32Array.from(this.cheetah.state());
    if (!this.planner) return this.act(Float64Array.from({ length: this.cheetah.nu }, () => 2 * this.random() - 1));
    const t0 = performance.now();
    const d = this.physics ? this.planner.decideWith(state, this.physics.rollout) : this.planner.decide(this.model, state);
    return this.act(this.decided(state, d, t0));
  }

  /** `step` with the decision's plans predicted by `pool` (pool.js: Web Workers), the same actions. */
  async stepPooled(pool, decideWithPool) {
    if (!this.planner || this.physics) return this.step();
    const state = Float32Array.from(this.cheetah.state());
    const t0 = performance.now();
    const d = await decideWithPool(this.planner, pool, state);
    return this.act(this.decided(state, d, t0));
  }

  decided(state, d, t0) {
    this.planSeconds += (performance.now() - t0) / 1000;
    this.decisions += 1;
    this.plan = { state, actions: d.plan, predictedReturn: d.predictedReturn };
    return d.actions;
  }

  act(action) {
    this.cheetah.step(action);
    const reward = this.dpwm.taskReward("cheetah-run", Float32Array.from(this.cheetah.state()));
    this.t += 1;
    this.ret += reward;
    return reward;
  }

  /** Decisions per second so far (`null` before the first, or in random mode). */
  get decisionsPerSecond() {
    return this.decisions ? this.decisions / this.planSeconds : null;
  }

  /**
   * What the planner expects of the plan in force at `horizons` (steps ahead), for the page's
   * ghosts: the model's predictions, or the true physics' rollout; raw states.
   */
  predicted(horizons) {
    if (!this.plan) return [];
    const nu = this.cheetah.nu;
    const seqs = horizons.map((h) => this.plan.actions.subarray(0, h * nu));
    const out = this.physics
      ? this.physics.rollout(this.plan.state, [this.plan.actions], Uint32Array.from(horizons))
      : this.model.predictBatch(this.plan.state, seqs);
    const n = out.length / horizons.length;
    return horizons.map((_, i) => out.subarray(i * n, (i + 1) * n));
  }

  free() {
    this.planner?.free();
    this.physics?.free();
  }
}
