//! The endpoint objective (Eq. `eq:k_step_loss`), `WorldModel::endpoint_loss`: the summed
//! squared error of the training forward pass, for every model kind.

mod common;
use burn::tensor::{Tensor, TensorData};
use common::*;
use dpwm::rng::Rng;
use dpwm::{ActionBatch, WorldModel};

#[test]
fn endpoint_loss_is_the_summed_squared_error_of_forward() {
    for (kind, env, d, step) in [
        ("dpwm", "hopper-hop", 14, 4),
        ("adm", "hopper-hop", 14, 4),
        ("one_step", "walker-run", 18, 6),
        ("mosim", "walker-run", 18, 6),
    ] {
        let m = model(kind, "cpu-small", env, 3);
        let mut rng = Rng::new(4);
        let (a, b) = (values(&mut rng, 5 * step), values(&mut rng, 17 * step));
        let space = m.config().actions();
        let batch = ActionBatch::new(space, &[&a, &b], &device()).unwrap();
        let tensor = |v: Vec<f32>| Tensor::<2>::from_data(TensorData::new(v, [2, d]), &device());
        let (obs, target) = (values(&mut rng, 2 * d), values(&mut rng, 2 * d));
        let pred: Vec<f32> = m
            .network
            .forward(tensor(obs.clone()), &batch)
            .into_data()
            .try_to_vec()
            .unwrap();
        let want: f32 = pred
            .iter()
            .zip(&target)
            .map(|(p, t)| (p - t) * (p - t))
            .sum();
        let loss = m
            .network
            .endpoint_loss(tensor(obs.clone()), &batch, tensor(target).into())
            .into_scalar::<f32>();
        assert!(
            (loss - want).abs() <= 1e-5 * want.max(1.0),
            "{kind}: {loss} vs {want}"
        );
        let zero = m
            .network
            .endpoint_loss(tensor(obs), &batch, tensor(pred).into())
            .into_scalar::<f32>();
        assert_eq!(zero, 0.0, "{kind}: a perfect prediction costs nothing");
    }
}
