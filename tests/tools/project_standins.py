"""Modules with the state_dict names and the forward interface of TEMOS's
ActorAgnosticEncoder / ActorAgnosticDecoder (Mathux/TEMOS, whose code is not
committed here), built from torch modules for the exporter's tests: what a
user's --module factory returns. The encoder fixtures (tests/data/encode)
are made by the projects' own classes; these stand in for them where a test
needs a live module (nhead and activation read from it, --check).

build_model() is also a --module factory: KPE_STANDIN (JSON) gives its
arguments, so that a test can ask the exporter for any variant."""

import json
import os

import torch
import torch.nn as nn


def sinusoidal_table(d_model, max_len=5000):
    # TEMOS's PositionalEncoding table (float32), kept as its persistent buffer [max_len, 1, d].
    position = torch.arange(0, max_len, dtype=torch.float).unsqueeze(1)
    div_term = torch.exp(torch.arange(0, d_model, 2).float() * (-torch.log(torch.tensor(10000.0)) / d_model))
    pe = torch.zeros(max_len, d_model)
    pe[:, 0::2] = torch.sin(position * div_term)
    pe[:, 1::2] = torch.cos(position * div_term)
    return pe[:, None]


class Table(nn.Module):
    def __init__(self, d_model):
        super().__init__()
        self.register_buffer("pe", sinusoidal_table(d_model))


def mask_of(lengths, frames):
    return torch.arange(frames)[None, :] < torch.tensor(lengths)[:, None]


class TemosStyleEncoder(nn.Module):
    """forward(features [N, T, nfeats], lengths) -> Normal(mu, exp(logvar) ** 0.5), as TEMOS's."""

    def __init__(self, nfeats, latent_dim, ff_size, num_layers, num_heads, activation):
        super().__init__()
        self.skel_embedding = nn.Linear(nfeats, latent_dim)
        self.mu_token = nn.Parameter(torch.randn(latent_dim))
        self.logvar_token = nn.Parameter(torch.randn(latent_dim))
        self.sequence_pos_encoding = Table(latent_dim)
        layer = nn.TransformerEncoderLayer(latent_dim, num_heads, ff_size, dropout=0.1, activation=activation)
        self.seqTransEncoder = nn.TransformerEncoder(layer, num_layers)

    def forward(self, features, lengths):
        n, frames, _ = features.shape
        x = self.skel_embedding(features).permute(1, 0, 2)
        tokens = torch.stack([self.mu_token, self.logvar_token])[:, None].expand(2, n, -1)
        sequence = torch.cat([tokens, x], 0)
        sequence = sequence + self.sequence_pos_encoding.pe[:len(sequence)]
        mask = torch.cat([torch.ones(n, 2, dtype=torch.bool), mask_of(lengths, frames)], 1)
        final = self.seqTransEncoder(sequence, src_key_padding_mask=~mask)
        return torch.distributions.Normal(final[0], final[1].exp().pow(0.5))


class TemosStyleDecoder(nn.Module):
    """forward(z [N, d], lengths) -> [N, T, nfeats], zero past each length, as TEMOS's."""

    def __init__(self, nfeats, latent_dim, ff_size, num_layers, num_heads, activation):
        super().__init__()
        self.sequence_pos_encoding = Table(latent_dim)
        layer = nn.TransformerDecoderLayer(latent_dim, num_heads, ff_size, dropout=0.1, activation=activation)
        self.seqTransDecoder = nn.TransformerDecoder(layer, num_layers)
        self.final_layer = nn.Linear(latent_dim, nfeats)

    def forward(self, z, lengths):
        mask = mask_of(lengths, max(lengths))
        queries = torch.zeros(max(lengths), len(lengths), z.shape[1], dtype=z.dtype)
        queries = queries + self.sequence_pos_encoding.pe[:max(lengths)]
        output = self.final_layer(self.seqTransDecoder(tgt=queries, memory=z[None], tgt_key_padding_mask=~mask))
        output[~mask.T] = 0
        return output.permute(1, 0, 2)


def build_model(nfeats=7, latent_dim=32, ff_size=48, num_layers=2, num_heads=4, activation="gelu", parts="both",
                shift_table=0.0, seed=0):
    """A TEMOS-shaped model: its motionencoder and motiondecoder (parts "both"),
    or one of them alone ("encoder", "decoder"). shift_table moves the
    positional buffers off the sinusoidal table (a module kpe cannot match)."""
    torch.manual_seed(seed)
    encoder = TemosStyleEncoder(nfeats, latent_dim, ff_size, num_layers, num_heads, activation).eval()
    decoder = TemosStyleDecoder(nfeats, latent_dim, ff_size, num_layers, num_heads, activation).eval()
    with torch.no_grad():
        for module in (encoder, decoder):
            module.sequence_pos_encoding.pe += shift_table
    if parts == "encoder":
        return encoder
    if parts == "decoder":
        return decoder
    model = nn.Module()
    model.motionencoder, model.motiondecoder = encoder, decoder
    return model.eval()


def build():
    """The --module factory: build_model(**json.loads($KPE_STANDIN))."""
    return build_model(**json.loads(os.environ.get("KPE_STANDIN", "{}")))
