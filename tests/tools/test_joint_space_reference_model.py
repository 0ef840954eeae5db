"""The reference model (models/joint_space.h5, or the file KPE_JOINT_SPACE_MODEL
names) read back into the training script's PyTorch classes
(tools/joint_space_model.py) and run by kpe.JointSpace on the CPU and every
Vulkan device: E_m and E_p, D_m and D_p from [z_m], [z_p] and [z_m, z_p]
within 1e-4 of PyTorch, on rows drawn from the model's own normalisation.
Skipped while the model file is absent (it lands with issue 20's training
branch)."""
import os

import numpy as np
import pytest

torch = pytest.importorskip("torch")
h5py = pytest.importorskip("h5py")
import kpe  # noqa: E402  (registered only where the module is built: a broken one must fail, not skip)

import joint_space_reference as R  # noqa: E402
from joint_space_model import JointSpace  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
MODEL = os.environ.get("KPE_JOINT_SPACE_MODEL", os.path.join(ROOT, "models", "joint_space.h5"))
DEVICES = ["cpu"] + [d["device"] for d in kpe.devices() if d["device"].startswith("vulkan")]
OFFSETS = np.array([0, 30, 105, 255], np.int64)  # the training windows' 30-150 frames


@pytest.fixture(scope="module")
def reference():
    if not os.path.exists(MODEL):
        pytest.skip(f"{MODEL} is absent")
    with h5py.File(MODEL) as f:
        a = f["motion_encoder"].attrs
        model = JointSpace(51, 392, int(a["d_model"]), int(a["nhead"]), int(a["num_layers"]),
                           int(a["dim_feedforward"]), 0.0)
        for name in ("motion_encoder", "kp_encoder", "motion_decoder", "kp_decoder"):
            state = {k: torch.from_numpy(f[name][k][()]) for k in f[name]}
            getattr(model, name).load_state_dict(state)
        mean, std = f["mean"][()], f["std"][()]
    model.eval()
    return model, mean, std


@pytest.mark.parametrize("device", DEVICES)
def test_reference_model_equals_pytorch(reference, device):
    model, mean, std = reference
    rng = np.random.default_rng(0)
    features = (mean + std * rng.normal(0.0, 1.0, (OFFSETS[-1], 51))).astype(np.float32)
    kp = rng.choice([-1.0, 0.0, 1.0], (OFFSETS[-1], 392), p=[0.2, 0.6, 0.2]).astype(np.float32)
    js = kpe.JointSpace(MODEL, device=device)
    z = js.encode(motion=features, kp=kp, offsets=OFFSETS)
    z_m = R.encode(model.motion_encoder, (features - mean) / std, OFFSETS)
    z_p = R.encode(model.kp_encoder, kp, OFFSETS)
    assert np.abs(z["z_m"] - z_m).max() < 1e-4 and np.abs(z["z_p"] - z_p).max() < 1e-4
    lengths = np.diff(OFFSETS)
    for given, memories in (({"z_m": z_m}, [[a] for a in z_m]), ({"z_p": z_p}, [[b] for b in z_p]),
                            ({"z_m": z_m, "z_p": z_p}, [[a, b] for a, b in zip(z_m, z_p)])):
        x = (js.decode(lengths, **given, output="motion") - mean) / std  # compared normalised, as trained
        assert np.abs(x - R.decode(model.motion_decoder, memories, lengths)).max() < 1e-4, list(given)
        values = js.decode(lengths, **given, output="kp")
        assert np.abs(values - R.decode(model.kp_decoder, memories, lengths)).max() < 1e-4, list(given)
