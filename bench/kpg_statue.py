#!/usr/bin/env python3
"""Motions that a person would call still, one per KPG prompt, for `kpe kpg eval`.

  sway    a standing pose whose every joint sways by 1 cm: joint j moves along its
          own random direction by 1 cm * sin(2 pi t / period_j + phase_j), a period of
          1 to 2 s each, so the signs of its phrases hold for many frames
  jitter  the same pose with independent noise of 1 cm (uniform in [-1, 1] cm per
          coordinate) on every joint in every frame, so signs flip every few frames

The pose is the first frame of the first sequence of --pose (a kpe corpus in KP form:
kp17 or kp15, e.g. a Bandai-Namco clip imported with `kpe import`), else a built
standing pose (kp17). Writes a kpe corpus: /joints [F, J, 3] float32, /offsets, /names
(the prompt's 0-based line number), /texts (the prompt), root attributes skeleton,
fps 30, units m, up_axis z.

  /usr/bin/python3 bench/kpg_statue.py --prompts ../shared/kp-reference/kpg.txt \
      --kind sway -o /tmp/statue.h5 [--pose pose.h5] [--frames 150] [--seed 0]
"""
import argparse
import os
import sys

import h5py
import numpy as np

# kp17 order (engine/motion/joints.h): metres, z up, right hip at +x.
BUILT_POSE = np.array([
    [0, 0, 1.0], [-0.1, 0, 0.95], [0.1, 0, 0.95], [-0.1, 0, 0.5], [0.1, 0, 0.5],
    [-0.1, 0, 0.1], [0.1, 0, 0.1], [0, 0, 1.5], [-0.2, 0, 1.45], [0.2, 0, 1.45],
    [0, 0, 1.7], [-0.25, 0, 1.2], [0.25, 0, 1.2], [-0.25, 0, 1.0], [0.25, 0, 1.0],
    [-0.03, 0.08, 1.72], [0.03, 0.08, 1.72]], dtype=np.float64)

SWAY_M = 0.01
PERIOD_S = (1.0, 2.0)  # seconds


def standing_pose(path):
    if not path:
        return BUILT_POSE, "kp17"
    with h5py.File(path, "r") as f:
        skeleton = f.attrs.get("skeleton", "kp17")
        skeleton = skeleton.decode() if isinstance(skeleton, bytes) else str(skeleton)
        if skeleton not in ("kp17", "kp15"):
            sys.exit(f"{path}: skeleton {skeleton!r}: a pose in KP form (kp17 or kp15) is needed")
        if f.attrs.get("units", "m") not in ("m", b"m") or f.attrs.get("up_axis", "z") not in ("z", b"z"):
            sys.exit(f"{path}: a corpus in metres, z up is needed (as kpe import writes)")
        return np.asarray(f["joints"][0], dtype=np.float64), skeleton


def motion(pose, kind, frames, rng):
    joints = pose.shape[0]
    if kind == "jitter":
        return pose[None] + rng.uniform(-SWAY_M, SWAY_M, size=(frames, joints, 3))
    direction = rng.normal(size=(joints, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    period = rng.uniform(PERIOD_S[0] * 30, PERIOD_S[1] * 30, size=joints)  # frames at 30 fps
    phase = rng.uniform(0, 2 * np.pi, size=joints)
    t = np.arange(frames)[:, None]
    offset = SWAY_M * np.sin(2 * np.pi * t / period[None] + phase[None])  # [T, J]
    return pose[None] + offset[..., None] * direction[None]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--prompts", required=True, help="prompt file, e.g. kpg.txt")
    ap.add_argument("--kind", choices=["sway", "jitter"], required=True)
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--pose", help="kpe corpus whose first frame is the standing pose")
    ap.add_argument("--frames", type=int, default=150, help="frames per motion (default 150: 5 s)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("-f", "--force", action="store_true")
    args = ap.parse_args()
    if os.path.exists(args.output) and not args.force:
        sys.exit(f"{args.output}: exists (--force overwrites)")
    with open(args.prompts, encoding="utf-8") as f:
        prompts = f.read().splitlines()
    pose, skeleton = standing_pose(args.pose)
    rng = np.random.default_rng(args.seed)
    n = len(prompts)
    tmp = args.output + ".partial"
    with h5py.File(tmp, "w") as f:
        joints = f.create_dataset("joints", (n * args.frames, pose.shape[0], 3), dtype=np.float32)
        for k in range(n):
            joints[k * args.frames:(k + 1) * args.frames] = motion(pose, args.kind, args.frames, rng)
        f["offsets"] = np.arange(n + 1, dtype=np.int64) * args.frames
        strings = h5py.string_dtype("utf-8")
        f.create_dataset("names", data=[str(k) for k in range(n)], dtype=strings)
        f.create_dataset("texts", data=prompts, dtype=strings)
        f.attrs["skeleton"] = skeleton
        f.attrs["fps"] = 30.0
        f.attrs["units"] = "m"
        f.attrs["up_axis"] = "z"
    os.replace(tmp, args.output)
    print(f"{args.output}: {n} {args.kind} motions of {args.frames} frames ({skeleton})")


if __name__ == "__main__":
    main()
