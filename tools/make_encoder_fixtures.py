#!/usr/bin/python3
"""Writes the encoder reference fixtures tests/data/encode/*.h5 with the
reference projects' own classes, built from their checkouts (not committed;
any clone of each will do):
  TEMOS  temos/model/motionencoder/actor.py ActorAgnosticEncoder,
         temos/model/motiondecoder/actor.py ActorAgnosticDecoder (the VAE)
  TMR    src/model/actor.py ACTORStyleEncoder
  ACTOR  src/models/architectures/transformer.py Encoder_TRANSFORMER
  MLD    mld/models/architectures/mld_vae.py MldVae (encode, and decode(mu) for the VAE)

Regenerate (Debian's python3-torch and python3-h5py):
  /usr/bin/python3 tools/make_encoder_fixtures.py TEMOS_CHECKOUT TMR_CHECKOUT ACTOR_CHECKOUT MLD_CHECKOUT \\
      tests/data/encode

What is stubbed, because /usr/bin/python3 lacks it and the classes use none
of it at inference: TEMOS's pytorch_lightning (LightningModule as
torch.nn.Module, save_hyperparameters keeping the constructor's arguments
as self.hparams) and its temos.data.tools package (only lengths_to_mask,
loaded from temos/data/tools/tensors.py itself: the package's __init__
imports the collate functions); TMR's einops (repeat for the one pattern
ACTORStyleEncoder uses). TMR's and ACTOR's files are loaded by path, so
that their packages' __init__ (text encoders, SMPL) are not run. MLD's
mld_vae.py needs nothing.

Each file is at once a weights file (/encoder, and /decoder for a VAE, both
written through export_model.py's source mapping from the class's own
state_dict, as a checkpoint's would be), a features file (/x, /offsets,
/names, /labels for ACTOR) and the reference (/expected_mu,
/expected_logvar; a VAE's /lengths and /expected_reconstruction, its
decoder run on mu), as tests/data/encode/README.md lists. The modules run in
eval mode (no dropout) and float64 on weights rounded to a few bits of
float32 (small gzip datasets), every LayerNorm gain and bias moved off its
initialisation.
"""

import copy
import importlib.util
import inspect
import os
import sys
import types

import h5py
import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_decoder_fixtures import randomize  # noqa: E402
from model_sources import (decoder_tensors, encoder_hyperparameters, encoder_tensors, hyperparameters,  # noqa: E402
                           write_group)
from reference_runs import run_decoder, run_encoder  # noqa: E402

STEPS_PER_SCALE = 4

# name, source, d_model, nhead, layers, ff, input_dim, activation, norm_first, kind, lengths, extra
#   extra: temos/tmr "vae" (bool), temos "decoder_layers" (a VAE fixture), actor "classes" and "joints"
#   (njoints, nfeats), mld "decoder" (a VAE fixture).
CONFIGS = [
    ("temos_d64_h4_l3_ff96_gelu_post_vae", "temos", 64, 4, 3, 96, 37, "gelu", False, "raw",
     [1, 300, 17, 2, 120], {"vae": True, "decoder_layers": 2}),
    ("temos_d256_h8_l1_ff64_relu_post_hml3d", "temos", 256, 8, 1, 64, 263, "relu", False, "humanml3d",
     [120, 1, 45], {"vae": True}),
    ("temos_d32_h1_l2_ff48_gelu_pre", "temos", 32, 1, 2, 48, 5, "gelu", True, "raw",
     [3, 300, 1, 64], {"vae": True}),
    ("tmr_d48_h3_l2_ff80_relu_vae", "tmr", 48, 3, 2, 80, 11, "relu", False, "raw",
     [1, 2, 300, 77], {"vae": True}),
    ("tmr_d128_h2_l4_ff200_gelu_tokens1", "tmr", 128, 2, 4, 200, 29, "gelu", False, "raw",
     [5, 250, 1], {"vae": False}),
    ("actor_d64_h2_l2_ff128_gelu_classes7", "actor", 64, 2, 2, 128, 15, "gelu", False, "raw",
     [60, 1, 300, 9], {"classes": 7, "joints": (5, 3)}),
    ("actor_d96_h6_l5_ff32_relu_classes3", "actor", 96, 6, 5, 32, 13, "relu", False, "raw",
     [2, 180, 33, 1, 5], {"classes": 3, "joints": (13, 1)}),
    ("mld_d32_h2_l3_ff64_relu_post_vae", "mld", 32, 2, 3, 64, 9, "relu", False, "raw",
     [1, 5, 196, 40, 300], {"decoder": True}),
    ("mld_d64_h4_l5_ff128_gelu_pre_hml3d", "mld", 64, 4, 5, 128, 263, "gelu", True, "humanml3d",
     [196, 2, 64, 13], {}),
]


def stub(name, **attributes):
    module = types.ModuleType(name)
    module.__dict__.update(attributes)
    sys.modules[name] = module
    return module


class LightningModule(torch.nn.Module):
    """pytorch_lightning.LightningModule as the TEMOS classes use it: a
    module whose save_hyperparameters() keeps its constructor's arguments."""

    def save_hyperparameters(self, logger=False):
        arguments = dict(inspect.currentframe().f_back.f_locals)
        arguments.update(arguments.pop("kwargs", {}))
        self.hparams = types.SimpleNamespace(**{k: v for k, v in arguments.items() if k not in ("self", "__class__")})


def load_file(name, path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def temos_classes(checkout):
    stub("pytorch_lightning", LightningModule=LightningModule)
    tensors = load_file("temos_tensors", os.path.join(checkout, "temos", "data", "tools", "tensors.py"))
    stub("temos.data.tools", lengths_to_mask=tensors.lengths_to_mask)
    sys.path.insert(0, os.path.abspath(checkout))
    from temos.model.motiondecoder.actor import ActorAgnosticDecoder
    from temos.model.motionencoder.actor import ActorAgnosticEncoder
    return ActorAgnosticEncoder, ActorAgnosticDecoder


def tmr_encoder_class(checkout):
    # ACTORStyleEncoder repeats its tokens with einops.repeat(t, "nbtoken dim -> bs nbtoken dim", bs=bs).
    stub("einops", repeat=lambda tensor, pattern, bs: tensor[None].expand(bs, *tensor.shape))
    return load_file("tmr_actor", os.path.join(checkout, "src", "model", "actor.py")).ACTORStyleEncoder


def actor_encoder_class(checkout):
    path = os.path.join(checkout, "src", "models", "architectures", "transformer.py")
    return load_file("actor_transformer", path).Encoder_TRANSFORMER


def mld_vae_class(checkout):
    sys.path.insert(0, os.path.abspath(checkout))
    from mld.models.architectures.mld_vae import MldVae
    return MldVae


def build(classes, source, d, nhead, layers, ff, input_dim, act, norm_first, extra):
    """(encoder module, decoder module or None, the model whose state_dict a checkpoint would hold)."""
    if source == "temos":
        encoder = classes["temos"][0](nfeats=input_dim, vae=extra["vae"], latent_dim=d, ff_size=ff,
                                      num_layers=layers, num_heads=nhead, activation=act)
        for layer in encoder.seqTransEncoder.layers:
            layer.norm_first = norm_first  # TEMOS builds post-norm layers; a pre-norm variant flips the flag
        if "decoder_layers" not in extra:
            return encoder, None, encoder
        decoder = classes["temos"][1](nfeats=input_dim, latent_dim=d, ff_size=ff, num_layers=extra["decoder_layers"],
                                      num_heads=nhead, activation=act)
        model = torch.nn.Module()  # TEMOS's Lightning module keeps them as motionencoder and motiondecoder
        model.motionencoder, model.motiondecoder = encoder, decoder
        return encoder, decoder, model
    if source == "tmr":
        encoder = classes["tmr"](nfeats=input_dim, vae=extra["vae"], latent_dim=d, ff_size=ff, num_layers=layers,
                                 num_heads=nhead, activation=act)
        return encoder, None, encoder
    if source == "actor":
        njoints, nfeats = extra["joints"]
        encoder = classes["actor"]("cvae", njoints, nfeats, 60, extra["classes"], True, "rot6d", True, True,
                                   latent_dim=d, ff_size=ff, num_layers=layers, num_heads=nhead, activation=act)
        model = torch.nn.Module()  # ACTOR's model keeps it as encoder
        model.encoder = encoder
        return encoder, None, model
    ablation = types.SimpleNamespace(MLP_DIST=False, PE_TYPE="mld")
    vae = classes["mld"](ablation, nfeats=input_dim, latent_dim=[1, d], ff_size=ff, num_layers=layers,
                         num_heads=nhead, dropout=0.1, arch="encoder_decoder", normalize_before=norm_first,
                         activation=act, position_embedding="learned")
    model = torch.nn.Module()  # MLD's Lightning module keeps it as vae
    model.vae = vae
    return vae, (vae if extra.get("decoder") else None), model


def features(seed, lengths, input_dim):
    # Multiples of 1/64: exact float32 values that gzip well.
    generator = torch.Generator().manual_seed(seed + 1000)
    x = torch.round(64 * torch.randn(sum(lengths), input_dim, generator=generator)) / 64
    offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
    return x.float().numpy(), offsets


def write_fixture(classes, folder, seed, config):
    name, source, d, nhead, layers, ff, input_dim, act, norm_first, kind, lengths, extra = config
    torch.manual_seed(seed)
    encoder, decoder, model = build(classes, source, d, nhead, layers, ff, input_dim, act, norm_first, extra)
    model.eval()
    randomize(model, seed, STEPS_PER_SCALE)
    x, offsets = features(seed, lengths, input_dim)
    labels = None
    if source == "actor":
        labels = torch.randint(0, extra["classes"], (len(lengths),), generator=torch.Generator().manual_seed(seed))
        labels = labels.numpy().astype(np.int64)
    mu, logvar = run_encoder(copy.deepcopy(encoder).double(), source, x, offsets, labels)
    state = {k: v.float() for k, v in model.state_dict().items()}
    tensors, architecture = encoder_tensors(state, source)
    path = os.path.join(folder, name + ".h5")
    with h5py.File(path, "w") as f:
        write_group(f, "encoder", tensors,
                    encoder_hyperparameters(tensors, architecture, nhead, act, norm_first, 1e-5, kind), compress=True)
        f.create_dataset("x", data=x, compression="gzip", shuffle=True)
        f["offsets"] = offsets
        f["names"] = np.array([f"{name}_{i}" for i in range(len(lengths))], dtype=h5py.string_dtype())
        if labels is not None:
            f["labels"] = labels
        f["expected_mu"] = mu.float().numpy()
        if logvar is not None:
            f["expected_logvar"] = logvar.float().numpy()
        if decoder is not None:
            decoded = decoder_tensors(state, source)
            write_group(f, "decoder", decoded, hyperparameters(decoded, nhead, act, norm_first, 1e-5, kind),
                        compress=True)
            f["lengths"] = np.array(lengths, dtype=np.int64)
            reconstruction = run_decoder(copy.deepcopy(decoder).double(), source, mu, lengths)
            f.create_dataset("expected_reconstruction", data=reconstruction.float().numpy(), compression="gzip",
                             shuffle=True)
    print(f"{path}: {os.path.getsize(path) / 1e3:.0f} KB")


def main():
    if len(sys.argv) < 5:
        raise SystemExit("usage: make_encoder_fixtures.py TEMOS TMR ACTOR MLD [OUTPUT_FOLDER] (checkouts)")
    temos, tmr, actor, mld = sys.argv[1:5]
    folder = sys.argv[5] if len(sys.argv) > 5 else os.path.join(os.path.dirname(__file__), "..", "tests", "data",
                                                                 "encode")
    os.makedirs(folder, exist_ok=True)
    classes = {"temos": temos_classes(temos), "tmr": tmr_encoder_class(tmr), "actor": actor_encoder_class(actor),
               "mld": mld_vae_class(mld)}
    for seed, config in enumerate(CONFIGS):
        write_fixture(classes, folder, 200 + seed, config)


if __name__ == "__main__":
    main()
