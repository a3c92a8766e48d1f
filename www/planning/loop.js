// The planning page's control loop, the same module in the page and in Node
// (tests/node/planning-page.test.mjs): an episode of cheetah-run in MuJoCo (physics.js), every
// action chosen by MPC over a world model (the package's Planner, the same Rust code as
// `dpwm plan`) or drawn at random; dm_control's reward (the package's taskReward) on each state.

/** How actions are chosen: MPC over a learned model, or uniform at random. */
export const MODES = {
  dpwm: "MPC over DPWM (cpu recipe, K_max 16)",
  "one-step": "MPC over the one-step MLP",
  random: "uniform random actions",
};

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
   * `model`: the WorldModel to plan with (unused in random mode); `settings`: the planner's.
   */
  constructor({ cheetah, dpwm, model, mode, seed = 0, settings = {} }) {
    if (!(mode in MODES)) throw new Error(`planning: unknown mode '${mode}' (${Object.keys(MODES).join(", ")})`);
    Object.assign(this, { cheetah, dpwm, model, mode });
    this.random = uniform(seed);
    this.planner = mode === "random" ? null : new dpwm.Planner(model, { ...settings, seed });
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
    let action;
    if (this.planner) {
      const t0 = performance.now();
      const d = this.planner.decide(this.model, state);
      this.planSeconds += (performance.now() - t0) / 1000;
      this.decisions += 1;
      this.plan = { state, actions: d.plan, predictedReturn: d.predictedReturn };
      action = d.actions;
    } else {
      action = Float64Array.from({ length: this.cheetah.nu }, () => 2 * this.random() - 1);
    }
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
   * The model's prediction of the plan in force at `horizons` (steps ahead): raw states back to
   * back, for the page's ghosts.
   */
  predicted(horizons) {
    if (!this.plan) return [];
    const nu = this.cheetah.nu;
    const seqs = horizons.map((h) => this.plan.actions.subarray(0, h * nu));
    const out = this.model.predictBatch(this.plan.state, seqs);
    const n = out.length / horizons.length;
    return horizons.map((_, i) => out.subarray(i * n, (i + 1) * n));
  }

  free() {
    this.planner?.free();
  }
}
