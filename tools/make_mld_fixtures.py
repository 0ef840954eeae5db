#!/usr/bin/python3
"""Writes the MLD decoder reference fixtures tests/data/decode/mld/*.h5 with
MLD's own code: MldVae (mld/models/architectures/mld_vae.py) is built from an
MLD checkout with its released decoder settings (arch encoder_decoder,
PE_TYPE mld, position_embedding learned), given random weights from a fixed
seed, and its own MldVae.decode runs on a batch of latents with lengths mixed
in one batch.

Regenerate (Debian's python3-torch and python3-h5py; MLD's checkout is not
committed, any clone of ChenFengYe/motion-latent-diffusion will do):
  /usr/bin/python3 tools/make_mld_fixtures.py /path/to/motion-latent-diffusion tests/data/decode/mld

The decoder part of the VAE's state_dict goes through export_model.py's
mld source, as a Lightning checkpoint's "vae." keys would. Each file is a
weights file, a latents file (/z, /lengths, /names) and the reference
/expected float32 [sum of lengths, output_dim], as make_decoder_fixtures.py
writes them; MLD's module runs in float64 on the rounded float32 weights.
"""

import os
import sys
import types

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from model_sources import canonical_tensors, hyperparameters  # noqa: E402
from make_decoder_fixtures import randomize, save_fixture  # noqa: E402

# Weights rounded to 1/2 of a power of two near their scale: MLD's decoders
# are large (two attentions and a skip projection per block), and the
# fixtures stay a few hundred KB with these few bits.
STEPS_PER_SCALE = 2

# name, d_model, nhead, num_layers, ff, output_dim, activation, normalize_before, output kind, lengths
CONFIGS = [
    ("mld_d32_h2_l3_ff64_relu_post", 32, 2, 3, 64, 7, "relu", False, "raw", [1, 5, 196, 40]),
    ("mld_d32_h4_l9_ff64_gelu_post", 32, 4, 9, 64, 5, "gelu", False, "kp", [120, 1, 33, 7]),
    ("mld_d64_h4_l5_ff128_gelu_pre", 64, 4, 5, 128, 12, "gelu", True, "raw", [196, 2, 64, 13]),
    ("mld_d128_h8_l3_ff256_relu_pre", 128, 8, 3, 256, 20, "relu", True, "raw", [77, 196, 1]),
    ("mld_d256_h4_l3_ff64_gelu_post_hml3d", 256, 4, 3, 64, 263, "gelu", False, "humanml3d", [196, 9, 2]),
]


def mld_vae_class(checkout):
    """MldVae from the checkout. mld_vae.py imports only torch, numpy and
    MLD's own modules (its package __init__ files import nothing else)."""
    sys.path.insert(0, os.path.abspath(checkout))
    from mld.models.architectures.mld_vae import MldVae
    return MldVae


def write_fixture(MldVae, folder, seed, config):
    name, d_model, nhead, layers, ff, out_dim, act, pre_norm, kind, lengths = config
    torch.manual_seed(seed)
    ablation = types.SimpleNamespace(MLP_DIST=False, PE_TYPE="mld")
    vae = MldVae(ablation, nfeats=out_dim, latent_dim=[1, d_model], ff_size=ff, num_layers=layers, num_heads=nhead,
                 dropout=0.1, arch="encoder_decoder", normalize_before=pre_norm, activation=act,
                 position_embedding="learned").eval()
    randomize(vae, seed, STEPS_PER_SCALE)
    generator = torch.Generator().manual_seed(seed + 1000)
    z = torch.randn(len(lengths), d_model, generator=generator).float()
    with torch.no_grad():
        # MldVae.decode builds float32 zero queries; the float64 module promotes them.
        feats = vae.double().decode(z.double()[None], lengths)  # [batch, frames, output], zero past each length
    expected = torch.cat([feats[s, :n] for s, n in enumerate(lengths)], 0).float().numpy()
    checkpoint = {"vae." + k: v.float() for k, v in vae.state_dict().items()}
    tensors = canonical_tensors(checkpoint, "mld")
    attrs = hyperparameters(tensors, nhead, act, pre_norm, 1e-5, kind)
    save_fixture(os.path.join(folder, name + ".h5"), tensors, attrs, z, lengths, expected)


def main():
    if len(sys.argv) < 2:
        raise SystemExit("usage: make_mld_fixtures.py MLD_CHECKOUT [OUTPUT_FOLDER]")
    folder = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), "..", "tests", "data",
                                                                 "decode", "mld")
    os.makedirs(folder, exist_ok=True)
    MldVae = mld_vae_class(sys.argv[1])
    for seed, config in enumerate(CONFIGS):
        write_fixture(MldVae, folder, 100 + seed, config)


if __name__ == "__main__":
    main()
