//! Dropout (`dpwm::dropout`, active in training): PyTorch's semantics on an autodiff device,
//! the identity elsewhere, from a per-thread stream scoped by `dropout::with_seed`.

use burn::tensor::{Device, Tensor};
use dpwm::dropout::{self, Dropout};

const N: usize = 100_000;

fn values(x: Tensor<1>) -> Vec<f32> {
    x.into_data().try_to_vec::<f32>().unwrap()
}

fn mask(device: &Device, n: usize) -> Vec<f32> {
    values(Dropout::new(0.1).forward(Tensor::ones([n], device)))
}

fn dropped(device: &Device, seed: u64) -> Vec<f32> {
    dropout::with_seed(seed, || mask(device, N))
}

#[test]
fn drops_p_of_the_elements_and_scales_the_rest() {
    let device = Device::flex().autodiff();
    let y = dropped(&device, 3);
    let zeros = y.iter().filter(|v| **v == 0.0).count() as f64 / N as f64;
    assert!((zeros - 0.1).abs() < 0.005, "dropped fraction {zeros}");
    assert!(y.iter().all(|v| *v == 0.0 || (*v - 1.0 / 0.9).abs() < 1e-6));
    assert_eq!(y, dropped(&device, 3), "same seed, same mask");
    assert_ne!(y, dropped(&device, 4), "other seed, other mask");
}

#[test]
fn the_gradient_is_the_mask() {
    let device = Device::flex().autodiff();
    let x = Tensor::<1>::ones([N], &device).require_grad();
    let y = dropout::with_seed(5, || Dropout::new(0.1).forward(x.clone()));
    let grads = y.clone().sum().backward();
    let grad = x.grad(&grads).expect("x takes part in the graph");
    assert_eq!(values(Tensor::from_inner(grad)), values(y));
}

#[test]
fn identity_at_inference_and_at_zero_probability() {
    let x = Tensor::<1>::ones([1000], &Device::flex());
    assert_eq!(values(Dropout::new(0.5).forward(x.clone())), values(x));
    let x = Tensor::<1>::ones([1000], &Device::flex().autodiff());
    assert_eq!(values(Dropout::new(0.0).forward(x.clone())), values(x));
}

#[test]
fn each_thread_has_its_own_stream() {
    let device = Device::flex().autodiff();
    let expected = [dropped(&device, 7), dropped(&device, 8)];
    let threads: Vec<_> = (0..4)
        .map(|i| {
            let device = device.clone();
            std::thread::spawn(move || (0..20).map(|_| dropped(&device, 7 + i % 2)).collect())
        })
        .collect();
    for (i, t) in threads.into_iter().enumerate() {
        let masks: Vec<Vec<f32>> = t.join().unwrap();
        assert!(
            masks.iter().all(|m| *m == expected[i % 2]),
            "thread {i} kept its own seed"
        );
    }
}

#[test]
fn a_nested_stream_gives_the_outer_one_back_where_it_was() {
    let device = Device::flex().autodiff();
    let plain = dropout::with_seed(9, || [mask(&device, 1000), mask(&device, 1000)]);
    let interrupted = dropout::with_seed(9, || {
        let first = mask(&device, 1000);
        let inner = dropout::with_seed(10, || mask(&device, 1000));
        assert_ne!(inner, first, "the inner scope draws from its own seed");
        [first, mask(&device, 1000)]
    });
    assert_eq!(plain, interrupted);
}
