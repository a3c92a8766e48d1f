//! Seeds fix weights and outputs.

mod common;
use common::*;
use dpwm::rng::Rng;

#[test]
fn same_seed_same_weights_and_outputs() {
    for kind in ["dpwm", "one_step", "adm"] {
        let (a, b, c) = (
            model(kind, "cpu-small", "cheetah-run", 42),
            model(kind, "cpu-small", "cheetah-run", 42),
            model(kind, "cpu-small", "cheetah-run", 43),
        );
        assert_eq!(
            a.to_bytes().unwrap(),
            b.to_bytes().unwrap(),
            "{kind}: same seed, same file"
        );
        assert_ne!(
            a.to_bytes().unwrap(),
            c.to_bytes().unwrap(),
            "{kind}: other seed, other weights"
        );
        let mut rng = Rng::new(13);
        let obs = values(&mut rng, 18);
        let act = values(&mut rng, 25 * 6);
        let pa = a.predict(&obs, &[&act]).unwrap();
        assert_eq!(pa, b.predict(&obs, &[&act]).unwrap(), "{kind}");
        assert_eq!(
            pa,
            a.predict(&obs, &[&act]).unwrap(),
            "{kind}: inference is deterministic (no dropout)"
        );
    }
}

#[test]
fn init_follows_pytorch_default_bounds() {
    let m = model("dpwm", "paper", "cheetah-run", 0);
    let bytes = m.to_bytes().unwrap();
    let file = safetensors::SafeTensors::deserialize(&bytes).unwrap();
    let fc1 = file
        .tensor("action_encoder.layers.0.ffn.fc1.weight")
        .unwrap();
    assert_eq!(
        fc1.shape(),
        [1024, 256],
        "Linear weights are stored [out, in]"
    );
    let w: Vec<f32> = fc1
        .data()
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect();
    let bound = 1.0 / 256f32.sqrt();
    let max = w.iter().fold(0f32, |m, v| m.max(v.abs()));
    assert!(
        max <= bound && max > 0.95 * bound,
        "U(-1/√fan_in, 1/√fan_in): max |w| = {max}, bound {bound}"
    );
    let norm = file.tensor("dynamics.blocks.3.norm.weight").unwrap();
    assert!(
        norm.data()
            .chunks_exact(4)
            .all(|b| f32::from_le_bytes(b.try_into().unwrap()) == 1.0)
    );
}
