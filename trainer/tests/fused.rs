//! Training goes through `dpwm::fused` too: on an autodiff device each function must be burn's
//! own op, so the gradients reach its input (the fused CPU path leaves the graph).

use burn::nn::GroupNormConfig;
use burn::tensor::activation::{gelu, sigmoid, silu, softmax};
use burn::tensor::{Bool, Device, Distribution, Tensor, TensorData};
use dpwm::fused;

type Op<'a> = &'a dyn Fn(Tensor<4>) -> Tensor<4>;

fn values(x: Tensor<4>) -> Vec<f32> {
    x.into_data().try_to_vec::<f32>().unwrap()
}

/// `d Σ(f(x)·w) / dx` for a fixed random `w`.
fn gradient(f: impl Fn(Tensor<4>) -> Tensor<4>, x: &Tensor<4>) -> Vec<f32> {
    let x = x.clone().require_grad();
    let w = Tensor::<4>::random(x.dims(), Distribution::Default, &x.device());
    let grads = (f(x.clone()) * w).sum().backward();
    let grad = x.grad(&grads).expect("x takes part in the graph");
    values(Tensor::from_inner(grad).reshape(x.dims()))
}

#[test]
fn fused_functions_keep_the_graph() {
    let device = Device::flex().autodiff();
    device.seed(11);
    let x = Tensor::<4>::random([2, 8, 6, 6], Distribution::Normal(0.0, 2.0), &device);
    let norm = GroupNormConfig::new(4, 8).init(&device);
    let mask = (0..2 * 6 * 6).map(|i| i % 3 != 0).collect();
    let allowed = Tensor::<4, Bool>::from_data(TensorData::new(mask, [2, 1, 6, 6]), &device);
    let forbidden = allowed.clone().bool_not().expand([2, 8, 6, 6]);
    let pairs: [(Op, Op); 4] = [
        (&|x| fused::group_norm_silu(&norm, x), &|x| {
            silu(norm.forward(x))
        }),
        (&fused::sigmoid, &sigmoid),
        (&fused::gelu, &gelu),
        (
            &|x| fused::masked_softmax(x, &allowed, 2.0),
            &|x: Tensor<4>| softmax((x / 2.0).mask_fill(forbidden.clone(), -1.0e9), 3),
        ),
    ];
    for (i, (ours, burn)) in pairs.iter().enumerate() {
        device.seed(12);
        let want = gradient(burn, &x);
        device.seed(12);
        assert_eq!(gradient(ours, &x), want, "function {i}");
    }
}
