//! Compute backends by name. flex (burn's pure-Rust CPU backend) is the default and always
//! built; the others need their cargo feature.

use anyhow::{Result, bail};
use burn::tensor::Device;

/// Backends compiled into this build.
pub fn available() -> Vec<&'static str> {
    let mut v = vec!["flex"];
    if cfg!(feature = "ndarray") {
        v.push("ndarray");
    }
    if cfg!(feature = "wgpu") {
        v.push("wgpu");
    }
    if cfg!(feature = "cuda") {
        v.push("cuda");
    }
    v
}

pub fn device(name: &str) -> Result<Device> {
    Ok(match name {
        "flex" => Device::flex(),
        // Deprecated in burn 0.22, kept to measure it against flex (docs/benchmarks.md).
        #[cfg(feature = "ndarray")]
        #[allow(deprecated)]
        "ndarray" => Device::ndarray(),
        #[cfg(feature = "wgpu")]
        "wgpu" => Device::wgpu(burn::tensor::DeviceKind::DefaultDevice),
        #[cfg(feature = "cuda")]
        "cuda" => Device::cuda(0),
        other => bail!(
            "backend '{other}' is not in this build (available: {}; build with --features ndarray/wgpu/cuda)",
            available().join(", ")
        ),
    })
}
