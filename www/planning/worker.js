// One Web Worker of pool.js: its own instance of the package and of the model, predicting the
// chunk of a decision's plans it is sent (`model.predictHorizons`).
import init, { WorldModel } from "../pkg/dpwm.js";

let model = null;
onmessage = async ({ data }) => {
  if (data.weights) {
    try {
      await init();
      model = WorldModel.fromBytes(new Uint8Array(await (await fetch(data.weights)).arrayBuffer()));
      model.setNumerics(data.numerics);
      postMessage({ ready: true });
    } catch (e) {
      postMessage({ ready: false, error: e.message });
    }
    return;
  }
  const { id, state, plans, horizons } = data;
  try {
    const out = model.predictHorizons(state, plans, horizons);
    postMessage({ id, out }, [out.buffer]);
  } catch (e) {
    postMessage({ id, error: e.message });
  }
};
