//! Fused CPU kernels for inference: the same functions as burn's ops, in fewer passes over memory.
//!
//! burn-flex runs `SiLU(GroupNorm(x))` as ten element-wise passes, each with its own allocation,
//! and takes `exp` from the scalar `expf`; on the pixel model that is most of a frame. Here the
//! values come out of the tensor once, the statistics take two passes and the output one, and
//! `exp` is a branch-free polynomial that the compiler vectorizes (AVX-512 natively where the CPU
//! has it, simd128 in wasm); `conv.rs` does the same for the convolutions of `E` and `D`,
//! `attention.rs` for `φ`'s windowed attention and `linear.rs` for products of a few rows. Only
//! burn-flex without autodiff takes this path; training and other devices run burn's ops, and
//! `tests/fused.rs` holds the two to the same numbers. GELU (`gelu.rs`) and LayerNorm
//! (`layer_norm.rs`) are backend extensions with their own backward, so training on flex runs
//! them too. [`Numerics::Exact`] sends every product through `linear.rs`'s kernel: with it,
//! these kernels give the same bits on every target (docs/numerics.md).

mod activation;
mod attention;
mod conv;
mod gelu;
mod kernel;
mod layer_norm;
mod linear;
pub use activation::{group_norm_silu, sigmoid, silu, tanh};
pub use attention::local_attention;
pub use conv::{conv_transpose2d, conv2d};
pub use gelu::{GeluOps, gelu};
pub(crate) use kernel::on_cpu_inference;
pub use kernel::{Numerics, with_numerics};
pub use layer_norm::{LayerNormKernels, LayerNormOps, layer_norm};
pub use linear::{LinearOps, linear, matmul};
