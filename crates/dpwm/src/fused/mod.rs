//! Fused CPU kernels: the same functions as burn's ops, in fewer passes over memory.
//!
//! burn-flex runs `SiLU(GroupNorm(x))` as ten element-wise passes, each with its own allocation,
//! and takes `exp` from the scalar `expf`; on the pixel model that is most of a frame. Here the
//! values come out of the tensor once, the statistics take two passes and the output one, and
//! `exp` is a branch-free polynomial that the compiler vectorizes (AVX-512 natively where the CPU
//! has it, simd128 in wasm); `conv.rs` does the same for the convolutions of `E` and `D`,
//! `attention.rs` for `φ`'s windowed attention and `linear.rs` for products of a few rows.
//! LayerNorm (`layer_norm.rs`), GroupNorm + SiLU (`group_norm.rs`), the convolutions
//! (`conv_train.rs`), `φ`'s attention (`attention_train.rs`), GELU with the FFN's dropout and the
//! residual adds with theirs (`dropped.rs`) and the sigmoid (`activation.rs`) are backend
//! extensions with their own backward, so training on burn-flex runs them too; the rest is
//! inference only, and other devices run burn's ops
//! (`tests/fused.rs` holds the two to the same numbers). [`Numerics::Exact`] sends every
//! product through `linear.rs`'s kernel: with it, these kernels give the same bits on every
//! target (docs/numerics.md).

mod activation;
mod attention;
mod attention_train;
#[cfg(feature = "autodiff")]
mod backward;
mod columns;
mod conv;
mod conv_train;
mod dropped;
mod gelu;
mod group_norm;
mod kernel;
mod layer_norm;
mod linear;
mod mask;
#[cfg(target_arch = "wasm32")]
mod rows_simd;
pub use activation::{SigmoidKernels, SigmoidOps, sigmoid, silu, tanh};
pub use attention::local_attention;
pub use attention_train::{
    AttentionKernels, AttentionOps, Window, local_attention_train, windowed_attention,
};
pub use conv::{conv_transpose2d, conv2d};
pub use conv_train::{ConvKernels, ConvOps};
pub use dropped::{DroppedKernels, DroppedOps, add_dropout, gelu_dropout};
pub use gelu::{GeluOps, gelu};
pub use group_norm::{GroupNormKernels, GroupNormOps, group_norm_silu};
pub use kernel::{Numerics, with_numerics};
pub(crate) use kernel::{on_cpu_inference, on_cpu_training};
pub use layer_norm::{LayerNormKernels, LayerNormOps, layer_norm};
pub use linear::{LinearOps, linear, matmul};
pub use mask::{dropout, with_seed};
