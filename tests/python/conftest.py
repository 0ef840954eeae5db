"""Shared pieces of the kpe Python tests: the built `kpe` CLI (KPE_CLI), the
motion they compare on, the devices there are. CTest sets PYTHONPATH to
build/python and passes the paths by environment."""
import os
import subprocess
import sys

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
        assert "vulkan validation:" not in done.stderr, done.stderr
        return done.stdout

    return run


@pytest.fixture(scope="session")
def h5py():
    return pytest.importorskip("h5py")


def has_vulkan():
    return any(d["device"].startswith("vulkan") for d in kpe.devices())


def running_in_ci():
    return bool(os.environ.get("CI"))


# cpu always; vulkan needs a device (lavapipe counts). As in the C++ tests
# (KPE_REQUIRE_VULKAN), a missing device skips the vulkan cases, except where
# the CI environment variable is set: CI installs lavapipe, so there a
# missing device is a broken setup and the cases fail.
DEVICES = ["cpu", pytest.param("vulkan", marks=pytest.mark.needs_vulkan)]


def pytest_configure(config):
    config.addinivalue_line("markers", "needs_vulkan: fails in CI, skips elsewhere, without a Vulkan device")


@pytest.fixture(autouse=True)
def _require_vulkan(request):
    if request.node.get_closest_marker("needs_vulkan") is None or has_vulkan():
        return
    if running_in_ci():
        pytest.fail("no Vulkan device found (CI is set, so a missing device is a failure)", pytrace=False)
    pytest.skip("no Vulkan device found (set CI=1 to make this a failure)")


@pytest.fixture(autouse=True)
def _no_validation_messages(capfd):
    """Under a Vulkan validation layer (.ci/run), the module prints each
    message as a "vulkan validation:" line on stderr (host/vulkan/
    validation_messages.h): any such line fails the test that caused it."""
    yield
    out, err = capfd.readouterr()
    sys.stdout.write(out)
    sys.stderr.write(err)
    messages = [line for line in err.splitlines() if line.startswith("vulkan validation:")]
    assert not messages, "\n".join(messages)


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
