"""A tiny joint-space model with random weights, written by the training
script's own classes and exporter (tools/joint_space_model.py,
tools/joint_space_export.py), and the PyTorch pipeline of `kpe reconstruct`
and `kpe interpolate` on it: the references the engine's commands and
kpe.JointSpace are compared against."""
import os
import sys

import numpy as np
import torch

TOOLS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools")
sys.path.insert(0, TOOLS)
from joint_space_export import export  # noqa: E402
from joint_space_model import JointSpace  # noqa: E402

FEATURES, KP = 51, 392
CONFIG = {"d_model": 16, "nhead": 2, "layers": 2, "ff": 32, "dropout": 0.0, "min_frames": 30, "max_frames": 150,
          "seed": 0}


def tiny_model(path, seed=0, skeleton="kp17"):
    """Random weights (non-trivial tokens and biases), mean and std; exported to `path`."""
    torch.manual_seed(seed)
    model = JointSpace(FEATURES, KP, CONFIG["d_model"], CONFIG["nhead"], CONFIG["layers"], CONFIG["ff"], 0.0)
    with torch.no_grad():
        for p in model.parameters():
            p.add_(0.05 * torch.randn_like(p))
    model.eval()
    rng = np.random.default_rng(seed)
    mean = rng.normal(0.0, 0.2, FEATURES).astype(np.float32)
    std = rng.uniform(0.3, 1.0, FEATURES).astype(np.float32)
    export(str(path), model, CONFIG, mean, std, skeleton, 0)
    return model, mean, std


def encode(encoder, rows, offsets):
    """mu of each sequence of rows [F, dim] (one sequence at a time: no padding)."""
    out = []
    with torch.no_grad():
        for a, b in zip(offsets[:-1], offsets[1:]):
            x = torch.from_numpy(np.ascontiguousarray(rows[a:b], np.float32))[None]
            mu, _ = encoder(x, torch.ones(1, b - a, dtype=torch.bool))
            out.append(mu[0].numpy())
    return np.stack(out)


def decode(decoder, memories, lengths):
    """memories: per sequence a list of latents ([z_m], [z_p] or [z_m, z_p])."""
    out = []
    with torch.no_grad():
        for tokens, length in zip(memories, lengths):
            memory = torch.from_numpy(np.stack(tokens).astype(np.float32))[:, None]
            given = torch.ones(1, len(tokens), dtype=torch.bool)
            out.append(decoder(memory, given, torch.ones(1, int(length), dtype=torch.bool))[0].numpy())
    return np.concatenate(out)


def classes(values, threshold=0.5):
    return np.where(np.abs(values) < threshold, 0.0, np.sign(values)).astype(np.float32)


def reconstruct_features(model, mean, std, features, offsets):
    z = encode(model.motion_encoder, (features - mean) / std, offsets)
    x = decode(model.motion_decoder, [[r] for r in z], np.diff(offsets))
    return x * std + mean


def interpolate_features(model, mean, std, features, kp, known, offsets):
    """The paper's procedure as the engine runs it (engine/joint/joint_space.h):
    kp at unknown frames 0; D_p([z_m, z_p]) classes replace them; D_m([z_m, E_p(kp')])."""
    kp = kp.astype(np.float32) * known[:, None]
    z_m = encode(model.motion_encoder, (features - mean) / std, offsets)
    z_p = encode(model.kp_encoder, kp, offsets)
    estimate = classes(decode(model.kp_decoder, [[a, b] for a, b in zip(z_m, z_p)], np.diff(offsets)))
    kp2 = np.where(known[:, None], kp, estimate)
    z_p2 = encode(model.kp_encoder, kp2, offsets)
    x = decode(model.motion_decoder, [[a, b] for a, b in zip(z_m, z_p2)], np.diff(offsets))
    return x * std + mean
