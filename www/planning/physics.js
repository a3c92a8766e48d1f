// The cheetah of cheetah-run in MuJoCo's WebAssembly build (@mujoco/mujoco): dm_control's own
// model (www/assets/cheetah/), stepped as dm_control steps it: one mj_step per action (the
// model's 0.01 s timestep is cheetah-run's control step). The same module in the page and in
// Node (tests/node/mujoco.test.mjs), which holds it to dm_control's trajectory.

/** The model's files, relative to its directory: cheetah.xml and what it includes. */
export const CHEETAH_FILES = ["cheetah.xml", "common/skybox.xml", "common/visual.xml", "common/materials.xml"];

let instances = 0;

export class Cheetah {
  /** `mujoco`: the loaded @mujoco/mujoco module; `files`: `{ path: XML text }` of CHEETAH_FILES. */
  constructor(mujoco, files) {
    const dir = `/cheetah-${instances++}`;
    for (const d of [dir, `${dir}/common`]) mujoco.FS.mkdir(d);
    for (const name of CHEETAH_FILES) {
      if (typeof files[name] !== "string") throw new Error(`cheetah: the model file ${name} is missing`);
      mujoco.FS.writeFile(`${dir}/${name}`, files[name]);
    }
    this.mujoco = mujoco;
    this.model = mujoco.MjModel.from_xml_path(`${dir}/cheetah.xml`);
    this.data = new mujoco.MjData(this.model);
    this.nq = this.model.nq;
    this.nv = this.model.nv;
    this.nu = this.model.nu;
  }

  /** Back to the model's rest state (MuJoCo's mj_resetData: qpos0, zero velocity, time 0). */
  reset() {
    this.mujoco.mj_resetData(this.model, this.data);
  }

  /** Sets the raw state `[qpos, qvel]` (what the datasets store and the planner reads). */
  setState(state) {
    if (state.length !== this.nq + this.nv) throw new Error(`cheetah: a state has ${this.nq + this.nv} values, got ${state.length}`);
    this.data.qpos.set(state.subarray(0, this.nq));
    this.data.qvel.set(state.subarray(this.nq));
    this.mujoco.mj_forward(this.model, this.data);
  }

  /** The raw state `[qpos, qvel]`, in double precision. */
  state() {
    const s = new Float64Array(this.nq + this.nv);
    s.set(this.data.qpos);
    s.set(this.data.qvel, this.nq);
    return s;
  }

  /** One control step under `action` (clipped to the actuators' [-1, 1], as dm_control does). */
  step(action) {
    const ctrl = this.data.ctrl;
    for (let i = 0; i < this.nu; i++) ctrl[i] = Math.min(1, Math.max(-1, action[i]));
    this.mujoco.mj_step(this.model, this.data);
  }

  free() {
    this.data.delete();
    this.model.delete();
  }
}
