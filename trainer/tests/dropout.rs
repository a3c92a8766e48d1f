//! Dropout (`dpwm::dropout`, active in training): PyTorch's semantics on an autodiff device,
//! the identity elsewhere, from a per-thread stream scoped by `dropout::training`.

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
    dropout::training(seed, || mask(device, N))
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
    let y = dropout::training(5, || Dropout::new(0.1).forward(x.clone()));
    let grads = y.clone().sum().backward();
    let grad = x.grad(&grads).expect("x takes part in the graph");
    assert_eq!(values(Tensor::from_inner(grad)), values(y));
}

#[test]
fn identity_outside_a_training_pass_and_at_zero_probability() {
    // Outside a training pass the identity on every device, an autodiff one included.
    for device in [Device::flex(), Device::flex().autodiff()] {
        let x = Tensor::<1>::ones([1000], &device);
        assert_eq!(values(Dropout::new(0.5).forward(x.clone())), values(x));
    }
    let x = Tensor::<1>::ones([1000], &Device::flex().autodiff());
    let y = dropout::training(1, || Dropout::new(0.0).forward(x.clone()));
    assert_eq!(values(y), values(x));
}

#[test]
fn the_training_pass_not_the_device_turns_it_on() {
    // The same mask in a training pass without autodiff as with it.
    let y = dropped(&Device::flex(), 3);
    assert!(y.contains(&0.0), "no value dropped");
    assert_eq!(y, dropped(&Device::flex().autodiff(), 3));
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
    let plain = dropout::training(9, || [mask(&device, 1000), mask(&device, 1000)]);
    let interrupted = dropout::training(9, || {
        let first = mask(&device, 1000);
        let inner = dropout::training(10, || mask(&device, 1000));
        assert_ne!(inner, first, "the inner scope draws from its own seed");
        [first, mask(&device, 1000)]
    });
    assert_eq!(plain, interrupted);
}
