//! `E` and `D`, the observation encoder and decoder (paper Sec. 2.3, "Observation
//! encoder/decoder", and App. `app:hyper`).

use burn::module::{Module, Param};
use burn::nn::conv::{Conv2d, Conv2dConfig, ConvTranspose2d, ConvTranspose2dConfig};
use burn::nn::{GroupNorm, GroupNormConfig, Linear, LinearConfig, PaddingConfig2d};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor};

use crate::config::{DpwmConfig, ObsSpace};
use crate::fused;
use crate::skip::Skip;

/// One stride-2 block: Conv(k=4, s=2, p=1) → GroupNorm → SiLU, halving the frame.
#[derive(Module, Debug)]
pub struct ConvBlock {
    pub conv: Conv2d,
    pub norm: GroupNorm,
}

/// Kernel, stride and padding of every block of `E` and `D` (App. `app:hyper`).
const KERNEL: usize = 4;
const STRIDE: usize = 2;
const PADDING: usize = 1;

impl ConvBlock {
    fn new(c_in: usize, c_out: usize, groups: usize, device: &Device) -> Self {
        let p = PADDING;
        let conv = Conv2dConfig::new([c_in, c_out], [KERNEL; 2])
            .with_stride([STRIDE; 2])
            .with_padding(PaddingConfig2d::Explicit(p, p, p, p))
            .init(device);
        Self {
            conv,
            norm: GroupNormConfig::new(groups, c_out).init(device),
        }
    }

    fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        fused::group_norm_silu(&self.norm, self.conv(x))
    }

    fn conv(&self, x: Tensor<4>) -> Tensor<4> {
        let bias = self.conv.bias.as_ref().map(|b| b.val());
        fused::conv2d(x, self.conv.weight.val(), bias, STRIDE, PADDING)
    }
}

/// `s_t = E(o_t)`.
///
/// - States: `layers` Linear layers of `width` with ReLU between them (not after the last),
///   ending at the latent width (paper: 4 layers, width 256, latent 256).
/// - Pixels: 5 [`ConvBlock`]s, 32-64-128-256-256 channels, 160×160 → 5×5, then flatten and
///   Linear to the latent (paper: 256).
#[derive(Module, Debug)]
pub struct ObsEncoder {
    pub mlp: Vec<Linear>,
    pub convs: Vec<ConvBlock>,
    pub proj: Option<Linear>,
}

impl ObsEncoder {
    pub fn new(c: &DpwmConfig, device: &Device) -> Self {
        match c.obs {
            ObsSpace::State { dim } => {
                let w = c.state_encoder.width;
                let n = c.state_encoder.layers.max(1);
                let mlp = (0..n)
                    .map(|i| {
                        let d_in = if i == 0 { dim } else { w };
                        let d_out = if i + 1 == n { c.latent } else { w };
                        LinearConfig::new(d_in, d_out).init(device)
                    })
                    .collect();
                Self {
                    mlp,
                    convs: vec![],
                    proj: None,
                }
            }
            ObsSpace::Pixels {
                channels,
                height,
                width,
            } => {
                let widths = &c.pixel_codec.channels;
                let convs = widths
                    .iter()
                    .enumerate()
                    .map(|(i, &out)| {
                        let c_in = match i {
                            0 => channels * c.frames,
                            _ => widths[i - 1],
                        };
                        ConvBlock::new(c_in, out, c.pixel_codec.groups, device)
                    })
                    .collect();
                let (h, w) = bottleneck(height, width, widths.len());
                let flat = widths[widths.len() - 1] * h * w;
                Self {
                    mlp: vec![],
                    convs,
                    proj: Some(LinearConfig::new(flat, c.latent).init(device)),
                }
            }
        }
    }

    /// `[B, D_obs]` (a state, or `frames` flattened `C×H×W` frames back to back, stacked here
    /// as `frames·C` channels) → `[B, latent]`.
    pub fn forward(&self, obs: Tensor<2>, space: &ObsSpace) -> Tensor<2> {
        self.forward_keeping(obs, space, 0).0
    }

    /// [`Self::forward`], and for pixels with `block ≥ 1` the output of the `block`-th
    /// convolution block too (`crate::skip`).
    pub fn forward_keeping(
        &self,
        obs: Tensor<2>,
        space: &ObsSpace,
        block: usize,
    ) -> (Tensor<2>, Option<Tensor<4>>) {
        match (*space, &self.proj) {
            (ObsSpace::Pixels { height, width, .. }, Some(proj)) => {
                let [b, n] = obs.dims();
                let mut x = obs.reshape([b, n / (height * width), height, width]);
                let mut kept = None;
                for (i, conv) in self.convs.iter().enumerate() {
                    x = conv.forward(x);
                    if i + 1 == block {
                        kept = Some(x.clone());
                    }
                }
                (fused::linear(proj, x.flatten(1, 3)), kept)
            }
            _ => {
                let mut x = obs;
                for (i, layer) in self.mlp.iter().enumerate() {
                    x = fused::linear(layer, x);
                    if i + 1 < self.mlp.len() {
                        x = relu(x);
                    }
                }
                (x, None)
            }
        }
    }

    /// This one-frame encoder as one that reads `frames` frames ([`DpwmConfig::frames`]) and,
    /// until trained further, looks at the last alone: the first convolution's weights on the
    /// earlier frames are zero, so the model predicts exactly as before (a warm start).
    pub fn reading_frames(mut self, frames: usize) -> Self {
        if let Some(first) = self.convs.first_mut() {
            let w = first.conv.weight.val();
            let [o, c, kh, kw] = w.dims();
            let zeros = Tensor::zeros([o, c * (frames - 1), kh, kw], &w.device());
            first.conv.weight = Param::from_tensor(Tensor::cat(vec![zeros, w], 1).detach());
        }
        self
    }
}

/// One stride-2 transposed block: ConvTranspose(k=4, s=2, p=1) → GroupNorm → SiLU, doubling the frame.
#[derive(Module, Debug)]
pub struct DeconvBlock {
    pub deconv: ConvTranspose2d,
    pub norm: GroupNorm,
}

fn deconv(c_in: usize, c_out: usize, device: &Device) -> ConvTranspose2d {
    ConvTranspose2dConfig::new([c_in, c_out], [KERNEL; 2])
        .with_stride([STRIDE; 2])
        .with_padding([PADDING; 2])
        .init(device)
}

/// `ô = D(ŝ)` for pixels, the mirror of [`ObsEncoder`]: Linear latent → 256×5×5, then
/// transposed blocks 256→256→128→64→32 (each GroupNorm + SiLU) and a last transposed conv
/// 32→3 without norm, ending in a sigmoid so frames lie in `[0, 1]` (App. `app:hyper`).
#[derive(Module, Debug)]
pub struct Decoder {
    pub proj: Linear,
    pub deconvs: Vec<DeconvBlock>,
    pub out: ConvTranspose2d,
}

impl Decoder {
    pub fn new(c: &DpwmConfig, device: &Device) -> Option<Self> {
        let ObsSpace::Pixels {
            channels,
            height,
            width,
        } = c.obs
        else {
            return None;
        };
        let widths: Vec<usize> = c.pixel_codec.channels.iter().rev().copied().collect();
        let (h, w) = bottleneck(height, width, widths.len());
        let proj = LinearConfig::new(c.latent, widths[0] * h * w).init(device);
        let deconvs = (0..widths.len() - 1)
            .map(|i| {
                let c_out = widths[i + 1];
                DeconvBlock {
                    deconv: deconv(widths[i], c_out, device),
                    norm: GroupNormConfig::new(c.pixel_codec.groups, c_out).init(device),
                }
            })
            .collect();
        let out = deconv(widths[widths.len() - 1], channels, device);
        Some(Self { proj, deconvs, out })
    }

    /// `[B, latent]` → `[B, C·H·W]` in `[0, 1]`; with `skip = (path, l, u)`, the path's `u`
    /// (from `E`'s `l`-th block) joins the block of the same size (`crate::skip`).
    pub fn forward(
        &self,
        latent: Tensor<2>,
        space: &ObsSpace,
        mut skip: Option<(&Skip, usize, Tensor<2>)>,
    ) -> Tensor<2> {
        let ObsSpace::Pixels { height, width, .. } = *space else {
            return latent;
        };
        let [b, _] = latent.dims();
        let n = self.deconvs.len() + 1;
        let (h, w) = bottleneck(height, width, n);
        let c0 = self.proj.weight.dims()[1] / (h * w);
        let mut x = fused::linear(&self.proj, latent.clone()).reshape([b, c0, h, w]);
        for (i, block) in self.deconvs.iter().enumerate() {
            x = fused::group_norm_silu(&block.norm, transposed(&block.deconv, x));
            // Block `i` doubles the frame to `E`'s size after its block `n − 1 − i`.
            if let Some((path, _, u)) = skip.take_if(|(_, l, _)| *l == n - 1 - i) {
                x = path.inject(x, latent.clone(), u);
            }
        }
        fused::sigmoid(transposed(&self.out, x)).flatten(1, 3)
    }
}

/// One transposed convolution of [`deconv`]'s shape.
fn transposed(deconv: &ConvTranspose2d, x: Tensor<4>) -> Tensor<4> {
    let bias = deconv.bias.as_ref().map(|b| b.val());
    fused::conv_transpose2d(x, deconv.weight.val(), bias)
}

/// Spatial size after `n` halvings.
fn bottleneck(height: usize, width: usize, n: usize) -> (usize, usize) {
    (height >> n, width >> n)
}
