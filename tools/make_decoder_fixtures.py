#!/usr/bin/python3
"""Writes the decoder reference fixtures tests/data/decode/*.h5: real
PyTorch modules in ACTOR's decoder structure (nn.TransformerDecoder of
nn.TransformerDecoderLayer, then finallayer; actionBiases when
class-conditional) with random weights from a fixed seed, a batch of latents
with lengths mixed in one batch, and PyTorch's output.

Regenerate (Debian's python3-torch and python3-h5py):
  /usr/bin/python3 tools/make_decoder_fixtures.py tests/data/decode

Each file is at once a weights file (/decoder, as tools/export_model.py
writes it), a latents file (/z, /lengths, /y when class-conditional) and the
reference: /expected float32 [sum of lengths, output_dim], the valid frames
of each sequence in order. The weights are rounded to 1/16 of a power of two
near their scale (a few significant bits), so that the shuffle + gzip
datasets stay small (a few MB in all); PyTorch then
runs in float64 on exactly those float32 values, so the reference carries no
float32 rounding of its own.
"""

import math
import os
import re
import sys

import h5py
import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from export_self_test import ActorStyleDecoder  # noqa: E402
from model_sources import hyperparameters, write_decoder_group  # noqa: E402

MAX_LEN = 5000  # ACTOR's and TMR's PositionalEncoding table

# name, d_model, nhead, layers, ff, output_dim, activation, norm_first, eps, classes, output kind, lengths
CONFIGS = [
    ("d32_h1_l1_relu_post", 32, 1, 1, 64, 7, "relu", False, 1e-5, 0, "raw", [1, 2, 5, 300]),
    ("d32_h4_l8_gelu_pre", 32, 4, 8, 64, 12, "gelu", True, 1e-5, 0, "kp", [17, 1, 120, 3, 64]),
    ("d64_h8_l2_ff2048_gelu_pre", 64, 8, 2, 2048, 9, "gelu", True, 1e-6, 0, "raw", [300, 1, 64, 13]),
    ("d128_h4_l2_relu_pre_classes", 128, 4, 2, 256, 20, "relu", True, 1e-5, 5, "raw", [120, 77, 1, 250, 3]),
    ("d256_h4_l1_ff1024_gelu_post_hml3d", 256, 4, 1, 1024, 263, "gelu", False, 1e-5, 0, "humanml3d", [120, 40, 2]),
    ("d512_h8_l1_ff64_gelu_post", 512, 8, 1, 64, 16, "gelu", False, 1e-5, 3, "raw", [2, 31, 300]),
]



def save_fixture(path, tensors, attrs, z, lengths, expected, y=None):
    """One fixture file: the weights group, the latents and PyTorch's output."""
    name = os.path.splitext(os.path.basename(path))[0]
    with h5py.File(path, "w") as f:
        write_decoder_group(f, tensors, attrs, compress=True)
        f["z"] = z.numpy()
        f["lengths"] = np.array(lengths, dtype=np.int64)
        f["names"] = np.array([f"{name}_{i}" for i in range(len(lengths))], dtype=h5py.string_dtype())
        if y is not None:
            f["y"] = y.numpy().astype(np.int64)
        f.create_dataset("expected", data=expected, compression="gzip", shuffle=True)
    print(f"{path}: {os.path.getsize(path) / 1e3:.0f} KB")

def positional_encoding(d_model):
    # ACTOR's PositionalEncoding, computed as it computes it (float32).
    pe = torch.zeros(MAX_LEN, d_model)
    position = torch.arange(0, MAX_LEN, dtype=torch.float).unsqueeze(1)
    div_term = torch.exp(torch.arange(0, d_model, 2).float() * (-np.log(10000.0) / d_model))
    pe[:, 0::2] = torch.sin(position * div_term)
    pe[:, 1::2] = torch.cos(position * div_term)
    return pe.unsqueeze(0).transpose(0, 1)


LAYER_NORM_WEIGHT = re.compile(r"(^|\.)norm\d?\.weight$")


def randomize(module, seed, steps_per_scale=16):
    """Random weights from `seed`, rounded to 1/steps_per_scale of a power of
    two near their scale (fewer steps: fewer bits, smaller gzip datasets)."""
    generator = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        for name, p in module.named_parameters():
            fan_in = p.shape[-1] if p.dim() > 1 else 1
            scale = 1.0 / math.sqrt(fan_in) if p.dim() > 1 else 0.2
            if LAYER_NORM_WEIGHT.search(name):
                values = 1.0 + 0.2 * torch.randn(p.shape, generator=generator)
            else:
                values = scale * torch.randn(p.shape, generator=generator)
            step = 2.0 ** math.floor(math.log2(scale)) / steps_per_scale
            p.copy_(torch.round(values / step) * step)


def forward(module, z, y, lengths):
    # Decoder_TRANSFORMER.forward, in float64, without the output zeroing.
    d_model = z.shape[1]
    frames = max(lengths)
    memory = z.clone()
    if y is not None:
        memory = memory + module.actionBiases[y]
    mask = torch.arange(frames)[None, :] < torch.tensor(lengths)[:, None]
    queries = torch.zeros(frames, len(lengths), d_model, dtype=torch.float64) + positional_encoding(d_model)[:frames].double()
    out = module.seqTransDecoder(tgt=queries, memory=memory[None], tgt_key_padding_mask=~mask)
    out = module.finallayer(out)  # [frames, batch, output]
    return torch.cat([out[:n, s] for s, n in enumerate(lengths)], 0)


def write_fixture(folder, seed, config):
    name, d_model, nhead, layers, ff, out_dim, act, norm_first, eps, classes, kind, lengths = config
    torch.manual_seed(seed)
    module = ActorStyleDecoder.build(d_model, nhead, layers, ff, out_dim, act, norm_first, eps, classes)
    randomize(module, seed)
    generator = torch.Generator().manual_seed(seed + 1000)
    z = torch.randn(len(lengths), d_model, generator=generator).float()
    y = torch.randint(0, classes, (len(lengths),), generator=generator) if classes else None
    with torch.no_grad():
        expected = forward(module.double(), z.double(), y, lengths).float().numpy()
    tensors = {k: v.float().numpy() for k, v in module.state_dict().items()}
    attrs = hyperparameters(tensors, nhead, act, norm_first, eps, kind)
    save_fixture(os.path.join(folder, name + ".h5"), tensors, attrs, z, lengths, expected, y)


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "tests", "data", "decode")
    os.makedirs(folder, exist_ok=True)
    for seed, config in enumerate(CONFIGS):
        write_fixture(folder, seed, config)


if __name__ == "__main__":
    main()
