#!/usr/bin/env python3
"""Cells where an "official" KP file of kpe disagrees with the released
JOI2KP run on the same corpus joints (each kpe joint at its SMPL-X index,
one sequence at a time, torch on the CPU), over the columns the KP file has
available; per column, the disagreeing cells. Exit 1 when any disagree.

  kpe extract CORPUS.h5 -o KP.h5 --profile official [--device cpu|vulkan]
  /usr/bin/python3 bench/compare_official_release.py CORPUS.h5 KP.h5 --released DIR
"""
import argparse
import sys

import h5py
import numpy as np

from released_kp import load_released

# kpe's 17 joints (engine/motion/joints.h order) -> the SMPL-X index JOI2KP reads.
SMPLX_INDEX = [0, 1, 2, 4, 5, 10, 11, 12, 16, 17, 15, 18, 19, 20, 21, 23, 24]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("corpus")
    parser.add_argument("kp")
    parser.add_argument("--released", required=True, help="checkout of Foruck/Kinematic-Phrases (kp.py)")
    args = parser.parse_args()
    released, why = load_released(args.released)
    if not released:
        sys.exit(f"compare_official_release: {why}")
    torch, model = released
    with h5py.File(args.corpus, "r") as c, h5py.File(args.kp, "r") as k:
        if k.attrs.get("profile") != "official":
            sys.exit(f"compare_official_release: {args.kp} is not an official-profile KP file")
        joints, offsets = c["joints"][:], c["offsets"][:]
        kp, available = k["kp"][:], k["available"][:].astype(bool)
        phrases = [p.decode() if isinstance(p, bytes) else str(p) for p in k["phrases"][:]]
    columns = np.nonzero(available)[0]
    differing, cells, by_column = 0, 0, {}
    with torch.no_grad():
        for n in range(len(offsets) - 1):
            a, b = offsets[n], offsets[n + 1]
            joi = np.zeros((b - a, 25, 3), np.float32)
            joi[:, SMPLX_INDEX[: joints.shape[1]]] = joints[a:b]
            want = model(torch.from_numpy(joi)).numpy()[:, columns]
            diff = want != kp[a:b, columns]
            differing += int(diff.sum())
            cells += diff.size
            for i in np.nonzero(diff.any(0))[0]:
                by_column[phrases[columns[i]]] = by_column.get(phrases[columns[i]], 0) + int(diff[:, i].sum())
    print(f"{differing} of {cells:,} cells differ from the released JOI2KP ({len(offsets) - 1} sequences)"
          + (": " + ", ".join(f"{p} {n}" for p, n in sorted(by_column.items())) if by_column else ""))
    sys.exit(1 if differing else 0)


if __name__ == "__main__":
    main()
