//! The ops layer: every op the model files call that has a faster path than burn's ops, each
//! behind one function that picks the path, so the model files never ask the device, the row
//! layout or the numerics mode.
//!
//! Each op holds its plain body (burn's tensor ops, run on every device but burn-flex) beside its
//! burn-flex kernel, which does the same in fewer passes over memory: burn-flex runs
//! `SiLU(GroupNorm(x))` as ten element-wise passes, each with its own allocation, and takes `exp`
//! from the scalar `expf`; here the values come out of the tensor once, the statistics take two
//! passes and the output one, and `exp` is a branch-free polynomial that the compiler vectorizes
//! (AVX-512 natively where the CPU has it, simd128 in wasm). The ops: the convolutions of `E` and
//! `D` (`conv.rs`, `conv_train.rs`), `φ`'s RoPE (`rope.rs`) and windowed attention
//! (`attention/`) on the rows `rows.rs` lays out, products of a few rows (`linear.rs`),
//! LayerNorm (`layer_norm.rs`), GroupNorm + SiLU (`group_norm.rs`), GELU with the FFN's dropout
//! and the residual adds with theirs (`dropped.rs`), the activations (`activation.rs`) and
//! dropout (`mask.rs`). Those with a training kernel are backend extensions whose backward is
//! recorded by the one node of `backward.rs`; `tests/fused.rs` and `tests/attention.rs` hold the
//! kernels to the plain bodies. [`Numerics::Exact`] sends every product through `linear.rs`'s
//! kernel: with it, these kernels give the same bits on every target (docs/numerics.md).

mod activation;
mod attention;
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
mod rope;
mod rows;
#[cfg(target_arch = "wasm32")]
mod rows_simd;
pub use activation::{SigmoidKernels, SigmoidOps, sigmoid, silu, tanh};
pub use attention::{
    AttentionKernels, AttentionOps, Band, Window, local_attention, local_attention_plain,
};
pub use conv::{conv_transpose2d, conv2d};
pub use conv_train::{ConvKernels, ConvOps};
pub use dropped::{DroppedKernels, DroppedOps, add_dropout, gelu_dropout};
pub use gelu::{GeluOps, gelu};
pub use group_norm::{GroupNormKernels, GroupNormOps, group_norm_silu};
pub use kernel::{Numerics, with_numerics};
pub use layer_norm::{LayerNormKernels, LayerNormOps, layer_norm};
pub use linear::{LinearOps, linear, linear_cat, matmul};
pub use mask::{dropout, training};
pub use rope::{Rope, RopeOps, Rotation, rope, rope_plain, rope_tables};
pub use rows::{Rows, pool};
