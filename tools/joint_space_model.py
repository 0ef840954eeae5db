"""The motion-KP joint space's networks (issue 20; the paper's section 4.2):
a TEMOS-style VAE encoder and an ACTOR-style decoder whose state_dict names
are kpe's canonical ones (engine/encode/encoder_weights.h,
engine/decode/decoder_weights.h), so that the engine runs them as exported.

Encoder (TEMOS's ActorAgnosticEncoder): skel_embedding Linear(input_dim, d);
the tokens mu_token and logvar_token [d] before the frames; the sinusoidal
positional encoding over tokens then frames; seqTransEncoder (post-norm
nn.TransformerEncoderLayer x num_layers, no final norm), padded frames
masked; mu and logvar are the outputs at the two tokens.

Decoder (ACTOR's Decoder_TRANSFORMER): zero queries plus the sinusoidal
positional encoding of the frame index, seqTransDecoder (nn.TransformerDecoder
x num_layers) with memory = the latents given ([z_m], [z_p] or [z_m, z_p],
no positional encoding: cross-attention treats them as a set), then
finallayer Linear(d, output_dim). The memory is always two tokens here with
a key padding mask saying which are given: a masked token's softmax weight is
exactly 0, so the result equals decoding from the given tokens alone.
"""
import math

import torch
from torch import nn


class PositionalEncoding(nn.Module):
    """TEMOS's and ACTOR's sinusoidal table: pe[p, 2i] = sin(p w_i),
    pe[p, 2i + 1] = cos(p w_i), w_i = 10000^(-2i / d); added to [T, B, d].
    Computed, not stored: no entry in the state_dict."""

    def __init__(self, d_model, dropout, max_len=5000):
        super().__init__()
        self.dropout = nn.Dropout(dropout)
        position = torch.arange(max_len, dtype=torch.float32)[:, None]
        div = torch.exp(torch.arange(0, d_model, 2, dtype=torch.float32) * (-math.log(10000.0) / d_model))
        pe = torch.zeros(max_len, 1, d_model)
        pe[:, 0, 0::2] = torch.sin(position * div)
        pe[:, 0, 1::2] = torch.cos(position * div)
        self.register_buffer("pe", pe, persistent=False)

    def forward(self, x):
        return self.dropout(x + self.pe[: x.shape[0]])


class TemosEncoder(nn.Module):
    def __init__(self, input_dim, d_model, nhead, num_layers, dim_feedforward, dropout, activation="gelu"):
        super().__init__()
        self.skel_embedding = nn.Linear(input_dim, d_model)
        self.mu_token = nn.Parameter(torch.randn(d_model))
        self.logvar_token = nn.Parameter(torch.randn(d_model))
        self.sequence_pos_encoding = PositionalEncoding(d_model, dropout)
        layer = nn.TransformerEncoderLayer(d_model, nhead, dim_feedforward, dropout, activation)
        self.seqTransEncoder = nn.TransformerEncoder(layer, num_layers, enable_nested_tensor=False)

    def forward(self, x, mask):
        """x [B, T, input_dim], mask bool [B, T] (True: a frame) -> mu, logvar [B, d]."""
        batch = x.shape[0]
        frames = self.skel_embedding(x).permute(1, 0, 2)
        tokens = torch.stack((self.mu_token, self.logvar_token))[:, None].expand(2, batch, -1)
        sequence = self.sequence_pos_encoding(torch.cat((tokens, frames), 0))
        padding = None if bool(mask.all()) else torch.cat(
            (torch.zeros(batch, 2, dtype=torch.bool, device=x.device), ~mask), 1)  # no mask: the faster path
        out = self.seqTransEncoder(sequence, src_key_padding_mask=padding)
        return out[0], out[1]


class ActorDecoder(nn.Module):
    def __init__(self, output_dim, d_model, nhead, num_layers, dim_feedforward, dropout, activation="gelu"):
        super().__init__()
        self.d_model = d_model
        self.sequence_pos_encoding = PositionalEncoding(d_model, dropout)
        layer = nn.TransformerDecoderLayer(d_model, nhead, dim_feedforward, dropout, activation)
        self.seqTransDecoder = nn.TransformerDecoder(layer, num_layers)
        self.finallayer = nn.Linear(d_model, output_dim)

    def forward(self, memory, memory_given, mask):
        """memory [M, B, d], memory_given bool [B, M] (True: a latent given),
        mask bool [B, T] -> [B, T, output_dim], 0 on padded frames."""
        frames, batch = mask.shape[1], mask.shape[0]
        queries = self.sequence_pos_encoding(torch.zeros(frames, batch, self.d_model, device=memory.device))
        padding = None if bool(mask.all()) else ~mask
        out = self.seqTransDecoder(queries, memory, tgt_key_padding_mask=padding, memory_key_padding_mask=~memory_given)
        return self.finallayer(out).permute(1, 0, 2) * mask[..., None]


class JointSpace(nn.Module):
    """The motion VAE and the KP VAE: motion_encoder, kp_encoder,
    motion_decoder, kp_decoder (the export's four groups)."""

    def __init__(self, motion_dim, kp_dim, d_model, nhead, num_layers, dim_feedforward, dropout):
        super().__init__()
        shape = (d_model, nhead, num_layers, dim_feedforward, dropout)
        self.motion_encoder = TemosEncoder(motion_dim, *shape)
        self.kp_encoder = TemosEncoder(kp_dim, *shape)
        self.motion_decoder = ActorDecoder(motion_dim, *shape)
        self.kp_decoder = ActorDecoder(kp_dim, *shape)


def sample(mu, logvar):
    return mu + torch.exp(0.5 * logvar) * torch.randn_like(mu)


def kl_to_prior(mu, logvar):
    """KL(N(mu, e^logvar) || N(0, I)), mean over samples and dimensions."""
    return 0.5 * torch.mean(torch.exp(logvar) + mu * mu - 1.0 - logvar)


def kl_between(mu_a, logvar_a, mu_b, logvar_b):
    """KL(N_a || N_b) of diagonal Gaussians, mean over samples and dimensions."""
    return 0.5 * torch.mean(logvar_b - logvar_a + (torch.exp(logvar_a) + (mu_a - mu_b) ** 2) / torch.exp(logvar_b) - 1.0)
