"""A PyTorch reference of the DPWM models, written from docs/weights-format.md alone.

It loads dpwm's `.safetensors` files by their documented tensor names with
`load_state_dict(strict=True)`, so a name, a shape or a meaning that the document gets wrong
fails here. Covers DPWM (state and pixel observations, continuous and discrete actions) and
ADM's direct prediction (K <= m).
"""

import json
import math

import torch
from safetensors import safe_open
from safetensors.torch import load_file
from torch import nn
import torch.nn.functional as F


def metadata(path):
    with safe_open(path, "pt") as f:
        return json.loads(f.metadata()["dpwm"])


def rope(x, theta):
    """x: (B, H, T, d), rotate-half RoPE at positions 0..T-1."""
    _, _, t, d = x.shape
    half = d // 2
    i = torch.arange(d) % half
    freq = theta ** (-2.0 * i / d)
    angle = torch.arange(t, dtype=torch.float32)[:, None] * freq[None, :]
    rotated = torch.cat([-x[..., half:], x[..., :half]], dim=-1)
    return x * angle.cos() + rotated * angle.sin()


class LocalAttention(nn.Module):
    def __init__(self, d, heads, theta, dropout):
        super().__init__()
        self.q_proj, self.k_proj = nn.Linear(d, d), nn.Linear(d, d)
        self.v_proj, self.out_proj = nn.Linear(d, d), nn.Linear(d, d)
        self.heads, self.theta = heads, theta
        self.dropout = nn.Dropout(dropout)

    def forward(self, x, allowed):
        b, t, d = x.shape
        split = lambda y: y.view(b, t, self.heads, d // self.heads).transpose(1, 2)
        q = rope(split(self.q_proj(x)), self.theta)
        k = rope(split(self.k_proj(x)), self.theta)
        v = split(self.v_proj(x))
        scores = q @ k.transpose(2, 3) / math.sqrt(d // self.heads)
        scores = scores.masked_fill(~allowed, -1.0e9)
        y = (self.dropout(scores.softmax(-1)) @ v).transpose(1, 2).reshape(b, t, d)
        return self.out_proj(y)


class FeedForward(nn.Module):
    def __init__(self, d, mult, dropout):
        super().__init__()
        self.fc1, self.fc2 = nn.Linear(d, d * mult), nn.Linear(d * mult, d)
        self.dropout = nn.Dropout(dropout)

    def forward(self, x):
        return self.fc2(self.dropout(F.gelu(self.fc1(x))))  # exact (erf) GELU


class EncoderLayer(nn.Module):
    def __init__(self, c):
        super().__init__()
        d = c["d_model"]
        self.norm1, self.norm2 = nn.LayerNorm(d), nn.LayerNorm(d)
        self.attn = LocalAttention(d, c["heads"], c["rope_theta"], c["dropout"])
        self.ffn = FeedForward(d, c["ffn_mult"], c["dropout"])
        self.dropout = nn.Dropout(c["dropout"])  # on both residual branches (training only)

    def forward(self, x, allowed):
        x = x + self.dropout(self.attn(self.norm1(x), allowed))
        return x + self.dropout(self.ffn(self.norm2(x)))


class ActionEncoder(nn.Module):
    def __init__(self, c, space):
        super().__init__()
        d = c["d_model"]
        if space["type"] == "continuous":
            self.proj = nn.Linear(space["dim"], d)
        else:
            self.embed = nn.Embedding(space["n"], d)
        self.layers = nn.ModuleList(EncoderLayer(c) for _ in range(c["layers"]))
        self.norm = nn.LayerNorm(d)
        self.window = c["window"]
        self.causal = c.get("causal", False)
        self.last_token = c.get("last_token", False)
        self.horizon_code = c.get("horizon_code", 0)

    def forward(self, actions, lengths=None):
        """actions: (B, T, A) floats or (B, T) int64 indices; `lengths` (B,) real steps
        (default: all T). The mean of the final-LayerNorm tokens of the real steps; with the
        options beyond the paper, then the last real token and the horizon code of ln K."""
        x = self.proj(actions) if hasattr(self, "proj") else self.embed(actions)
        b, t = x.shape[:2]
        lengths = torch.full((b,), t) if lengths is None else lengths
        pos = torch.arange(t)
        real = pos[None, :] < lengths[:, None]  # (B, T)
        ahead = pos[:, None] - pos[None, :]  # query i minus key j
        if self.causal:
            band = (ahead >= 0) & (ahead <= self.window)
        else:
            band = ahead.abs() <= self.window // 2
        allowed = (band[None] & real[:, None, :])[:, None]  # (B, 1, T, T)
        for layer in self.layers:
            x = layer(x, allowed)
        x = self.norm(x)
        w = real[..., None].float()
        z = [(x * w).sum(1) / w.sum(1)]
        if self.last_token:
            z.append(x[torch.arange(b), lengths - 1])
        if self.horizon_code:
            u = torch.log(lengths.float())[:, None] * (2.0 ** torch.arange(self.horizon_code // 2) / 4)
            z.append(torch.stack([u.sin(), u.cos()], dim=-1).flatten(1))
        return torch.cat(z, dim=-1)


class FilmBlock(nn.Module):
    def __init__(self, hidden, d_cond):
        super().__init__()
        self.norm = nn.LayerNorm(hidden)
        self.linear = nn.Linear(hidden, hidden)
        self.film = nn.Linear(d_cond, 2 * hidden)

    def forward(self, h, c):
        gamma, beta = self.film(c).chunk(2, dim=-1)
        return h + F.silu(self.linear(self.norm(h))) * (1 + gamma) + beta


class Dynamics(nn.Module):
    def __init__(self, c, d_cond, d_out):
        super().__init__()
        self.input = nn.Linear(d_cond, c["hidden"])
        self.blocks = nn.ModuleList(FilmBlock(c["hidden"], d_cond) for _ in range(c["blocks"]))
        self.head = nn.Linear(c["hidden"], d_out)

    def forward(self, s, z):
        c = torch.cat([s, z], dim=-1)
        h = F.silu(self.input(c))
        for block in self.blocks:
            h = block(h, c)
        return self.head(h)


class ConvBlock(nn.Module):
    def __init__(self, c_in, c_out, groups):
        super().__init__()
        self.conv = nn.Conv2d(c_in, c_out, 4, stride=2, padding=1)
        self.norm = nn.GroupNorm(groups, c_out)

    def forward(self, x):
        return F.silu(self.norm(self.conv(x)))


class DeconvBlock(nn.Module):
    def __init__(self, c_in, c_out, groups):
        super().__init__()
        self.deconv = nn.ConvTranspose2d(c_in, c_out, 4, stride=2, padding=1)
        self.norm = nn.GroupNorm(groups, c_out)

    def forward(self, x):
        return F.silu(self.norm(self.deconv(x)))


class ObsEncoder(nn.Module):
    def __init__(self, c):
        super().__init__()
        obs = c["obs"]
        if obs["type"] == "state":
            n, w = c["state_encoder"]["layers"], c["state_encoder"]["width"]
            dims = [obs["dim"]] + [w] * (n - 1) + [c["latent"]]
            self.mlp = nn.ModuleList(nn.Linear(a, b) for a, b in zip(dims, dims[1:]))
        else:
            ch, groups = c["pixel_codec"]["channels"], c["pixel_codec"]["groups"]
            ins = [obs["channels"] * c.get("frames", 1)] + ch[:-1]
            self.convs = nn.ModuleList(ConvBlock(a, b, groups) for a, b in zip(ins, ch))
            side = (obs["height"] >> len(ch)) * (obs["width"] >> len(ch))
            self.proj = nn.Linear(ch[-1] * side, c["latent"])

    def forward(self, x, keep=0):
        """s_t, and with keep = l the output of the l-th conv block (the skip path's e_l)."""
        if hasattr(self, "mlp"):
            for i, layer in enumerate(self.mlp):
                x = layer(x)
                x = F.relu(x) if i + 1 < len(self.mlp) else x
            return x, None
        kept = None
        for i, block in enumerate(self.convs):
            x = block(x)
            kept = x if i + 1 == keep else kept
        return self.proj(x.flatten(1)), kept


class Skip(nn.Module):
    """model.skip: d <- d + film(s_hat) * conv3x3(e_l), one scale per channel."""

    def __init__(self, channels, latent):
        super().__init__()
        self.conv = nn.Conv2d(channels, channels, 3, padding=1)
        self.film = nn.Linear(latent, channels)


class Decoder(nn.Module):
    def __init__(self, c):
        super().__init__()
        obs, groups = c["obs"], c["pixel_codec"]["groups"]
        ch = c["pixel_codec"]["channels"][::-1]
        self.hw = (obs["height"] >> len(ch), obs["width"] >> len(ch))
        self.proj = nn.Linear(c["latent"], ch[0] * self.hw[0] * self.hw[1])
        self.deconvs = nn.ModuleList(DeconvBlock(a, b, groups) for a, b in zip(ch, ch[1:]))
        self.out = nn.ConvTranspose2d(ch[-1], obs["channels"], 4, stride=2, padding=1)

    def forward(self, s, skip=None, level=0, u=None):
        x = self.proj(s).view(s.shape[0], -1, *self.hw)
        for i, block in enumerate(self.deconvs):
            x = block(x)
            if skip is not None and len(self.deconvs) - i == level:
                x = x + skip.film(s)[:, :, None, None] * u
        return torch.sigmoid(self.out(x))


class Dpwm(nn.Module):
    """o_{t+K} = D(g(E(o_t), phi(a_{t:t+K-1}))), paper Eq. (pipeline)."""

    def __init__(self, c):
        super().__init__()
        pixels = c["obs"]["type"] == "pixels"
        d_out = c["latent"] if pixels else c["obs"]["dim"]
        self.obs_encoder = ObsEncoder(c)
        a = c["action_encoder"]
        self.action_encoder = ActionEncoder(a, c["actions"])
        z_width = a["d_model"] * (2 if a.get("last_token") else 1) + a.get("horizon_code", 0)
        self.dynamics = Dynamics(c["dynamics"], c["latent"] + z_width, d_out)
        if pixels:
            self.decoder = Decoder(c)
        self.level = c.get("skip", 0)
        if self.level:
            self.skip = Skip(c["pixel_codec"]["channels"][self.level - 1], c["latent"])

    def forward(self, obs, actions, lengths=None):
        s, e = self.obs_encoder(obs, self.level)
        s = self.dynamics(s, self.action_encoder(actions, lengths))
        if not hasattr(self, "decoder"):
            return s
        if self.level:
            return self.decoder(s, self.skip, self.level, self.skip.conv(e))
        return self.decoder(s)


class ResBlock(nn.Module):
    def __init__(self, h):
        super().__init__()
        self.linear, self.norm = nn.Linear(h, h), nn.LayerNorm(h)

    def forward(self, x):
        return self.norm(x + F.silu(self.linear(x)))


class Adm(nn.Module):
    """ADM's direct prediction: a GRU over [s_t, a_i], residual blocks, s_t + Delta."""

    def __init__(self, c):
        super().__init__()
        d_in = c["obs"]["dim"] + c["actions"]["dim"]
        self.gru = nn.GRU(d_in, c["hidden"], c["gru_layers"], batch_first=True)
        self.blocks = nn.ModuleList(ResBlock(c["hidden"]) for _ in range(c["res_blocks"]))
        self.head = nn.Linear(c["hidden"], c["obs"]["dim"])

    def forward(self, s, actions):
        tokens = torch.cat([s[:, None, :].expand(-1, actions.shape[1], -1), actions], dim=-1)
        h = self.gru(tokens)[0][:, -1]
        for block in self.blocks:
            h = block(h)
        return s + self.head(h)


def gru_state_dict(weights):
    """Our `gru.{n}.{ih,hh}.{weight,bias}` names as nn.GRU's `weight_ih_l{n}` etc."""
    out = {}
    for name, value in weights.items():
        parts = name.split(".")
        if parts[0] == "gru":
            out[f"gru.{parts[3]}_{parts[2]}_l{parts[1]}"] = value
        else:
            out[name] = value
    return out


def load(path):
    """(model, metadata) for a dpwm weights file."""
    meta = metadata(path)
    weights = load_file(path)
    if meta["kind"] == "dpwm":
        model = Dpwm(meta["config"])
    elif meta["kind"] == "adm":
        model, weights = Adm(meta["config"]), gru_state_dict(weights)
    else:
        raise ValueError(f"no reference for kind {meta['kind']!r}")
    model.load_state_dict(weights, strict=True)
    return model.eval(), meta
