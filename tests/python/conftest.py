"""Shared pieces of the kpe Python tests: the built `kpe` CLI (KPE_CLI), the
motion they compare on, the devices there are. CTest sets PYTHONPATH to
build/python and passes the paths by environment."""
import os
import subprocess

import numpy as np
import pytest

import kpe


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("KPE_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("KPE_CLI does not name the built kpe command")

    def run(*args):
        done = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        assert done.returncode == 0, f"kpe {' '.join(map(str, args))}: {done.stderr}"
        return done.stdout

    return run


@pytest.fixture(scope="session")
def h5py():
    return pytest.importorskip("h5py")


def has_vulkan():
    return any(d["device"].startswith("vulkan") for d in kpe.devices())


# cpu always; vulkan where a device (lavapipe counts) exists.
DEVICES = ["cpu", pytest.param("vulkan", marks=pytest.mark.skipif(not has_vulkan(), reason="no Vulkan device"))]


def smooth_motion(rng, frames, joints, scale=1.0):
    """[frames, joints, 3] float32: a body-sized cloud of joints drifting
    smoothly, so that every phrase type changes sign now and then."""
    base = rng.normal(0.0, 0.4, size=(1, joints, 3))
    noise = rng.normal(0.0, 0.02, size=(frames + 8, joints, 3))
    # A moving mean over 9 frames smooths the steps.
    steps = np.stack([noise[k:k + frames] for k in range(9)]).mean(axis=0)
    return ((base + np.cumsum(steps, axis=0)) * scale).astype(np.float32)


def ragged(rng, lengths, joints, scale=1.0):
    """A ragged batch: joints [F, J, 3] and offsets [N + 1]."""
    parts = [smooth_motion(rng, t, joints, scale) for t in lengths]
    offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
    return np.concatenate(parts), offsets
