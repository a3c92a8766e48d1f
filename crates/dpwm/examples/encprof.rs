use burn::tensor::Device;
use dpwm::{Model, ModelConfig};
fn main() {
    let env = "pong";
    let m = Model::new(
        ModelConfig::preset("dpwm", "cpu-small", env).unwrap(),
        env,
        0,
        &Device::flex(),
    )
    .unwrap();
    let frame = vec![0.15f32; 3 * 160 * 160];
    let t = std::time::Instant::now();
    for _ in 0..300 {
        let _ = m.encode(&frame).unwrap();
    }
    eprintln!("{:?} per encode", t.elapsed() / 300);
}
