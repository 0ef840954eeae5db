#!/usr/bin/python3
"""The joint space's pipelines in PyTorch (tools/joint_space_model.py's modules
loaded from a kpe weights file, docs/file-layouts.md#joint-space-model), step for
step as `kpe reconstruct`, `kpe interpolate` and `kpe modify` run them
(host/joint/joint_batch.cpp): the motion VAE alone and the PyTorch side of
bench/joint_space_measurements.py.

  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE PYTHONPATH=build/python \\
    /usr/bin/python3 bench/joint_space_torch.py CORPUS --model M.h5 \\
    [--mask-ratio 0.5 --seed 0] [--threads 2] [--batch 64] [-o OUT.h5]

interpolates every clip of a 30 fps CORPUS and prints one JSON line: clips,
frames, seconds (from the corpus in memory to the output joints: conformance,
KP extraction with kpe, the networks in PyTorch, the seams) and clips/s; with -o
it writes the output corpus (kp17, 30 fps, the input's names).

Interpolation of a clip with masked 30 fps frames: the masked frames filled by
linear interpolation of the known ones (the motion encoder was trained on whole
clips), the representation (15 fps, canonicalised) and the KP of that motion, the
KP of masked model frames set to 0 (unknown); z_m = E_m(x), z_p = E_p(p), the
estimated KP classify(D_p([z_m, z_p])) in every cell not kept (known frames',
edited cells); then D_m([z_m, E_p(estimated KP)]); back to 30 fps (odd frames
halfway) and joined to the known frames (joint_space_motion.join_seams). The
latents are the posterior means."""
import argparse
import json
import os
import sys
import time

import h5py
import numpy as np
import torch

import kpe

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tools"))
sys.path.insert(0, HERE)
from joint_space_model import JointSpace  # noqa: E402
import joint_space_motion as motion  # noqa: E402

KP_CLASS_THRESHOLD = 0.5  # the joint space's KP classes: 0 below it, else the sign (engine/joint/joint_space.h)


def load(path):
    """(JointSpace in eval mode, mean [51], std [51]) of a weights file."""
    with h5py.File(path, "r") as f:
        a = f["motion_encoder"].attrs
        model = JointSpace(int(f.attrs["feature_dim"]), int(f.attrs["kp_dim"]), int(a["d_model"]), int(a["nhead"]),
                           int(a["num_layers"]), int(a["dim_feedforward"]), 0.0)
        state = {f"{group}.{name}": torch.from_numpy(f[group][name][()])
                 for group in ("motion_encoder", "kp_encoder", "motion_decoder", "kp_decoder") for name in f[group]}
        model.load_state_dict(state)
        mean, std = torch.from_numpy(f["mean"][()]), torch.from_numpy(f["std"][()])
    return model.eval(), mean, std


def classify(values):
    return (values > KP_CLASS_THRESHOLD).float() - (values < -KP_CLASS_THRESHOLD).float()


class Networks:
    """The four networks on padded [B, T, ...] tensors; valid bool [B, T]."""

    def __init__(self, path):
        self.model, self.mean, self.std = load(path)

    def encode_motion(self, features, valid):
        return self.model.motion_encoder((features - self.mean) / self.std * valid[..., None], valid)[0]

    def encode_kp(self, kp, valid):
        return self.model.kp_encoder(kp * valid[..., None], valid)[0]

    @staticmethod
    def memory(z_m, z_p):
        """The decoders' memory [2, B, d] (z_m, z_p; an absent one 0) and which are given [B, 2]."""
        present = z_m if z_m is not None else z_p
        tokens = [z if z is not None else torch.zeros_like(present) for z in (z_m, z_p)]
        given = torch.tensor([z_m is not None, z_p is not None])[None].expand(len(present), 2)
        return torch.stack(tokens), given

    def decode_motion(self, z_m, z_p, valid):
        out = self.model.motion_decoder(*self.memory(z_m, z_p), valid)
        return (out * self.std + self.mean) * valid[..., None]

    def decode_kp(self, z_m, z_p, valid):
        """The KP decoder's values (classify gives the classes)."""
        return self.model.kp_decoder(*self.memory(z_m, z_p), valid)

    def interpolate(self, features, kp, kept, valid):
        """The paper's procedure; kept bool [B, T, 392]: the cells of kp that stay."""
        z_m = self.encode_motion(features, valid)
        estimate = classify(self.decode_kp(z_m, self.encode_kp(kp, valid), valid))
        return self.decode_motion(z_m, self.encode_kp(torch.where(kept, kp, estimate), valid), valid)


def batches(lengths, size):
    """Clip indices in batches of similar lengths (sorted), so that little is padded."""
    order = np.argsort(lengths, kind="stable")
    return [order[i:i + size] for i in range(0, len(order), size)]


def padded(arrays):
    out = np.zeros((len(arrays), max(len(a) for a in arrays), *arrays[0].shape[1:]), arrays[0].dtype)
    valid = np.zeros(out.shape[:2], bool)
    for b, a in enumerate(arrays):
        out[b, :len(a)] = a
        valid[b, :len(a)] = True
    return torch.from_numpy(out), torch.from_numpy(valid)


def given_kp(kp30, masked30, edits):
    """The KP the procedure is given at 15 fps and the cells it keeps: a known
    frame's phrases, a masked frame's 0 (unknown), an edit's cells (column,
    class, first, last in 30 fps frames) its class."""
    kp = kp30[::motion.FRAME_STEP].astype(np.float32)
    kept = np.repeat(~masked30[::motion.FRAME_STEP, None], kp.shape[1], 1)
    kp[~kept] = 0.0
    model_frames = np.arange(len(kp)) * motion.FRAME_STEP
    for column, value, first, last in edits:
        inside = (model_frames >= first) & (model_frames <= last)
        kp[inside, column] = value
        kept[inside, column] = True
    return kp, kept


def run(networks, clips, task, masks=None, edits=None, batch=64, subset=None):
    """Every clip of `clips` (joint_space_motion.Clips) through `task`:
    "motion" (D_m([E_m(x)]) of the whole clip), "kp" (D_p([E_p(p)])),
    "alone" (the motion VAE alone on the masked clip: D_m([E_m(x)]), seams
    joined), "interpolate" (masks [T] per clip, True: masked) or the same
    with edits {clip: [(column, class, first, last)]} (modify). Per clip:
    joints [T, 17, 3] at 30 fps, or KP int8 [T, 392] for "kp"; with
    `subset` (clip indices) only those (the others None)."""
    lengths = np.diff(clips.offsets)
    outputs = [None] * len(clips)
    chosen = np.arange(len(clips)) if subset is None else np.asarray(subset)
    with torch.no_grad():
        for picked in batches(lengths[chosen], batch):
            group = chosen[picked]
            given = [clips.clip(n) for n in group]
            masked = [masks[n] if masks is not None else np.zeros(len(g), bool) for n, g in zip(group, given)]
            filled = [motion.fill_linear(g, m) if m.any() else g for g, m in zip(given, masked)]
            offsets = np.concatenate(([0], np.cumsum([len(f) for f in filled]))).astype(np.int64)
            joints = np.concatenate(filled)
            r = kpe.motion_representation(joints, offsets, skeleton=clips.skeleton)
            features, valid = padded([r["features"][r["offsets"][b]:r["offsets"][b + 1]] for b in range(len(group))])
            if task == "kp":
                kp, _ = padded([clips.clip_kp(n)[::motion.FRAME_STEP].astype(np.float32) for n in group])
                values = networks.decode_kp(None, networks.encode_kp(kp, valid), valid).numpy()
                for b, n in enumerate(group):
                    outputs[n] = classify(torch.from_numpy(motion.to_30fps(values[b, :valid[b].sum()],
                                                                           lengths[n]))).numpy().astype(np.int8)
                continue
            if task in ("motion", "alone"):
                decoded = networks.decode_motion(networks.encode_motion(features, valid), None, valid)
            else:
                kp30 = motion.kp_of(joints, offsets, clips.skeleton)
                pieces = [given_kp(kp30[offsets[b]:offsets[b + 1]], masked[b], (edits or {}).get(n, []))
                          for b, n in enumerate(group)]
                kp, _ = padded([p[0] for p in pieces])
                kept, _ = padded([p[1] for p in pieces])
                decoded = networks.interpolate(features, kp, kept, valid)
            world = kpe.joints_from_representation(np.concatenate([decoded[b, :valid[b].sum()].numpy()
                                                                   for b in range(len(group))]),
                                                   r["offsets"], r["rotation"], r["translation"],
                                                   skeleton=clips.skeleton)
            for b, n in enumerate(group):
                out = motion.to_30fps(world[r["offsets"][b]:r["offsets"][b + 1]], lengths[n])
                outputs[n] = out if task == "motion" else motion.join_seams(out, given[b], masked[b])
    return outputs


def main(argv=None):
    p = argparse.ArgumentParser(prog="joint_space_torch.py", description=__doc__.split("\n\n")[0])
    p.add_argument("corpus")
    p.add_argument("--model", required=True)
    p.add_argument("--mask-ratio", type=float, default=0.5)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--batch", type=int, default=64)
    p.add_argument("-o", "--output")
    args = p.parse_args(argv)
    torch.set_num_threads(args.threads)
    networks = Networks(args.model)
    corpus = kpe.read_corpus(args.corpus)
    started = time.monotonic()
    clips = motion.Clips(corpus)
    masks = motion.random_masks(np.diff(clips.offsets), args.mask_ratio, args.seed)
    outputs = run(networks, clips, "interpolate", masks, batch=args.batch)
    seconds = time.monotonic() - started
    if args.output:
        kpe.write_corpus(args.output, np.concatenate(outputs), clips.offsets, clips.names, skeleton="kp17", fps=30.0,
                         force=True)
    print(json.dumps({"clips": len(clips), "frames": int(clips.offsets[-1]), "seconds": round(seconds, 3),
                      "clips_per_second": round(len(clips) / seconds, 2), "threads": torch.get_num_threads()}))


if __name__ == "__main__":
    main()
