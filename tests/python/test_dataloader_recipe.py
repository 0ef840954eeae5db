"""The PyTorch DataLoader recipe of docs/python.md, run as written on a corpus of mixed
rates: each item is its sequence conformed at its own rate, the KP of
`kpe extract` on the same corpus."""
import pathlib
import re

import numpy as np
import pytest

import kpe
from conftest import smooth_motion

README = pathlib.Path(__file__).resolve().parents[2] / "docs" / "python.md"


def recipe_code():
    """docs/python.md's python block that builds a torch DataLoader."""
    blocks = re.findall(r"^```python\n(.*?)^```$", README.read_text(), flags=re.S | re.M)
    loaders = [b for b in blocks if "torch.utils.data.DataLoader" in b]
    assert len(loaders) == 1, "docs/python.md has one DataLoader recipe"
    return loaders[0]


def kp_length(frames, fps):
    """The CLI's resampling rule (engine/motion/conform.cpp resampled_length):
    the frames at k/30 s within a sequence of `frames` frames at `fps`."""
    return int(np.floor((frames - 1) * (30.0 / fps) + 1e-6)) + 1


def test_the_recipe_conforms_each_sequence_at_its_own_rate(cli, h5py, tmp_path, monkeypatch):
    pytest.importorskip("torch")
    # A CMU-like 120 fps clip of 1,102 frames between two at other rates,
    # under a root fps of 30 that only the 30 fps one has.
    frames, rates = [90, 1102, 41], [30.0, 120.0, 20.0]
    rng = np.random.default_rng(1)
    joints = np.concatenate([smooth_motion(rng, t, 24) for t in frames])
    offsets = np.concatenate([[0], np.cumsum(frames)]).astype(np.int64)
    kpe.write_corpus(tmp_path / "corpus.h5", joints, offsets, ["walk", "cmu_120", "slow"], skeleton="smpl",
                     fps=30.0, sequence_fps=rates)
    cli("extract", tmp_path / "corpus.h5", "-o", tmp_path / "kp.h5", "--device", "cpu", "--quiet")
    with h5py.File(tmp_path / "kp.h5", "r") as f:
        expected, expected_offsets = f["kp"][...], f["offsets"][...]
    assert list(np.diff(expected_offsets)) == [kp_length(t, r) for t, r in zip(frames, rates)] == [90, 276, 61]

    monkeypatch.chdir(tmp_path)  # the recipe opens "corpus.h5"
    scope = {}
    exec(compile(recipe_code(), str(README), "exec"), scope)
    items = [kp.numpy() for kp in scope["loader"]]
    assert [len(kp) for kp in items] == [90, 276, 61]
    assert np.concatenate(items).tobytes() == expected.tobytes()
