"""kpe.JointSpace on a tiny random model (joint_space_reference.py: the
training script's classes and exporter) against PyTorch: E_m and E_p, D_m
and D_p from [z_m], [z_p] and [z_m, z_p], interpolate and modify on the
representation's rows, within 1e-4 on the CPU and every Vulkan device;
known rows exactly as given; bad arguments refused. (CTest: skipped, 77,
without torch, h5py or pytest.)"""
import numpy as np
import pytest

torch = pytest.importorskip("torch")
import kpe  # noqa: E402  (registered only where the module is built: a broken one must fail, not skip)

import joint_space_reference as R  # noqa: E402
from test_joint_space_commands import fill, join  # noqa: E402

DEVICES = ["cpu"] + [d["device"] for d in kpe.devices() if d["device"].startswith("vulkan")]
OFFSETS = np.array([0, 20, 53, 60], np.int64)


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    path = tmp_path_factory.mktemp("js") / "model.h5"
    return (path, *R.tiny_model(path, seed=3))


def inputs(seed=0):
    rng = np.random.default_rng(seed)
    features = rng.normal(0.0, 0.5, (OFFSETS[-1], R.FEATURES)).astype(np.float32)
    kp = rng.integers(-1, 2, (OFFSETS[-1], R.KP)).astype(np.float32)
    return features, kp


@pytest.mark.parametrize("device", DEVICES)
def test_encoders_and_decoders_equal_pytorch(model, device):
    path, torch_model, mean, std = model
    js = kpe.JointSpace(str(path), device=device)
    features, kp = inputs()
    z = js.encode(motion=features, kp=kp, offsets=OFFSETS)
    z_m = R.encode(torch_model.motion_encoder, (features - mean) / std, OFFSETS)
    z_p = R.encode(torch_model.kp_encoder, kp, OFFSETS)
    assert np.abs(z["z_m"] - z_m).max() < 1e-4 and np.abs(z["z_p"] - z_p).max() < 1e-4
    lengths = np.diff(OFFSETS)
    for given, memories in (({"z_m": z_m}, [[a] for a in z_m]), ({"z_p": z_p}, [[b] for b in z_p]),
                            ({"z_m": z_m, "z_p": z_p}, [[a, b] for a, b in zip(z_m, z_p)])):
        motion = js.decode(lengths, **given, output="motion")
        expected = R.decode(torch_model.motion_decoder, memories, lengths) * std + mean
        assert np.abs(motion - expected).max() < 1e-4, (device, list(given))
        values = js.decode(lengths, **given, output="kp")
        assert np.abs(values - R.decode(torch_model.kp_decoder, memories, lengths)).max() < 1e-4


@pytest.mark.parametrize("device", DEVICES)
def test_interpolate_and_modify_equal_pytorch(model, device):
    path, torch_model, mean, std = model
    js = kpe.JointSpace(str(path), device=device)
    features, kp = inputs(1)
    known = np.random.default_rng(2).random(OFFSETS[-1]) < 0.5
    known[OFFSETS[:-1]] = True
    out = js.interpolate(features, kp, known, OFFSETS)
    spans = list(zip(OFFSETS[:-1], OFFSETS[1:]))
    filled = np.concatenate([fill(features[a:b], known[a:b]) for a, b in spans])
    decoded = R.interpolate_features(torch_model, mean, std, filled, kp, known, OFFSETS)
    expected = np.concatenate([join(decoded[a:b], features[a:b], known[a:b]) for a, b in spans])
    assert np.array_equal(out["motion"][known], features[known])
    assert np.abs(out["motion"] - expected).max() < 1e-4
    assert np.array_equal(out["kp"][known], kp[known])
    modified = js.modify(features, kp, OFFSETS, [(1, "pp:left_wrist:ud", 1, 5, 15)])
    inside = np.zeros(OFFSETS[-1], bool)
    inside[OFFSETS[1] + 5:OFFSETS[1] + 16] = True
    assert np.array_equal(modified["motion"][~inside], features[~inside])
    column = [p["id"] for p in kpe.catalog()].index("pp:left_wrist:ud")
    assert (modified["kp"][inside, column] == 1).all()


def test_bad_arguments(model):
    js = kpe.JointSpace(str(model[0]), device="cpu")
    features, kp = inputs()
    with pytest.raises(kpe.InputError, match="unknown phrase"):
        js.modify(features, kp, OFFSETS, [(0, "pp:left_wrist:sideways", 1, 1, 3)])
    with pytest.raises(kpe.InputError, match="outside sequence"):
        js.modify(features, kp, OFFSETS, [(0, "pp:left_wrist:ud", 1, 10, 25)])
    with pytest.raises(kpe.InputError, match="51"):
        js.encode(motion=features[:, :50], offsets=OFFSETS)
    with pytest.raises(kpe.InputError, match="no known frame"):
        js.interpolate(features, kp, np.zeros(OFFSETS[-1], bool), OFFSETS)
