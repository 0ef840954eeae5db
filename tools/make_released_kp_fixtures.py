#!/usr/bin/env python3
"""Writes tests/data/released_kp/*.kp2: the Kinematic Phrases that the
released extraction (JOI2KP in kp.py of Foruck/Kinematic-Phrases, loaded by
bench/released_kp.py) computes on the real HumanML3D clips of
../shared/motion-samples/humanml3d, for the fidelity test of kpe's `official`
profile (tests/engine/kp/test_official_fidelity.cpp). Run once, by hand:

  git --git-dir=/work/.mirror/Foruck+Kinematic-Phrases/repo archive HEAD | tar -x -C RELEASED
  /usr/bin/python3 tools/make_released_kp_fixtures.py --released RELEASED \\
      ../shared/motion-samples/humanml3d/000000.npy ../shared/motion-samples/humanml3d/012314.npy

The clips are SMPL-22 joints (the first 22 joints of SMPL-X, in its order),
Y up; the released code reads 25 SMPL-X joints, Z up. Each clip is turned Z up
by (x, y, z) -> (x, -z, y) (a rotation, so right-handed as before), its
joints put at their SMPL-X indices, the jaw and eyes left at 0 (the test
compares no column that reads an eye), every frame kept (no resampling). The
test applies the same rotation and picks the same joints.

File layout (little to parse in C++, 2 bits a cell): one text line
"kp2 FRAMES 392 SHA256_OF_THE_CLIP_FILE\\n", then the [FRAMES, 392] classes
row-major, four cells a byte, cell k in bits 2(k % 4) .. 2(k % 4) + 1 of byte
k / 4, stored as class + 1 (0, 1, 2); the last byte padded with 0 bits.
"""
import argparse
import hashlib
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench"))
from released_kp import load_released  # noqa: E402

COLUMNS = 392


def z_up(joints):
    """[T, J, 3] Y up -> Z up: (x, y, z) -> (x, -z, y)."""
    return np.stack([joints[..., 0], -joints[..., 2], joints[..., 1]], axis=-1)


def packed(classes):
    cells = (classes.astype(np.int16).ravel() + 1).astype(np.uint8)
    assert cells.max() <= 2
    cells = np.concatenate([cells, np.zeros((-len(cells)) % 4, np.uint8)]).reshape(-1, 4)
    return (cells[:, 0] | cells[:, 1] << 2 | cells[:, 2] << 4 | cells[:, 3] << 6).astype(np.uint8).tobytes()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("clips", nargs="+", help="HumanML3D new_joints .npy files, (T, 22, 3)")
    parser.add_argument("--released", required=True, help="checkout of Foruck/Kinematic-Phrases (kp.py)")
    parser.add_argument("-o", "--output", default=os.path.join(os.path.dirname(__file__), "..", "tests", "data",
                                                                "released_kp"))
    args = parser.parse_args()
    released, why = load_released(os.path.abspath(args.released))
    if not released:
        sys.exit(f"make_released_kp_fixtures: {why}")
    torch, model = released
    os.makedirs(args.output, exist_ok=True)
    for clip in args.clips:
        raw = open(clip, "rb").read()
        joints = np.load(clip).astype(np.float32)
        if joints.ndim != 3 or joints.shape[1:] != (22, 3):
            sys.exit(f"make_released_kp_fixtures: {clip}: shape {joints.shape}, not (T, 22, 3)")
        joi = np.zeros((len(joints), 25, 3), np.float32)
        joi[:, :22] = z_up(joints)
        with torch.no_grad():
            classes = model(torch.from_numpy(joi)).numpy()
        assert classes.shape == (len(joints), COLUMNS), classes.shape
        name = os.path.join(args.output, os.path.splitext(os.path.basename(clip))[0] + ".kp2")
        header = f"kp2 {len(joints)} {COLUMNS} {hashlib.sha256(raw).hexdigest()}\n".encode()
        with open(name + ".tmp", "wb") as out:
            out.write(header + packed(classes))
        os.replace(name + ".tmp", name)
        print(f"{name}: {len(joints)} frames, {int((classes != 0).sum())} nonzero cells")


if __name__ == "__main__":
    main()
