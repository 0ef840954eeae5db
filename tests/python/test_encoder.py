"""kpe.Encoder against PyTorch's own classes (the fixtures of tests/data/encode)
and against `kpe encode` on the same data."""
import glob
import os

import numpy as np
import pytest

import kpe
from conftest import DEVICES

FIXTURES = os.environ.get("KPE_ENCODE_FIXTURES", "")
PATHS = sorted(glob.glob(os.path.join(FIXTURES, "*.h5")))


def fixture(h5py, path):
    with h5py.File(path, "r") as f:
        return {k: f[k][...] for k in ("x", "offsets", "labels", "expected_mu", "expected_logvar") if k in f}


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("path", PATHS, ids=[os.path.basename(p)[:-3] for p in PATHS])
def test_encode_matches_pytorch_and_the_cli(cli, h5py, tmp_path, device, path):
    f = fixture(h5py, path)
    encoder = kpe.Encoder(path, device=device)
    result = encoder.encode(f["x"], f["offsets"], f.get("labels"))
    assert sorted(result) == sorted(k for k in ("mu", "logvar") if "expected_" + k in f)
    for k, v in result.items():
        assert v.dtype == np.float32 and v.shape == f["expected_" + k].shape
        np.testing.assert_allclose(v, f["expected_" + k], rtol=1e-4, atol=1e-4)
    out = tmp_path / "z.h5"
    cli("encode", "--weights", path, "--features", path, "-o", out, "--device", device, "--quiet")
    with h5py.File(out, "r") as z:
        for k, v in result.items():
            assert z[k][...].tobytes() == v.tobytes(), k
    # The weights stay loaded: a second call gives the same.
    assert encoder.encode(f["x"], f["offsets"], f.get("labels"))["mu"].tobytes() == result["mu"].tobytes()


def test_a_sequence_alone_equals_it_in_a_batch(h5py):
    path = os.path.join(FIXTURES, "temos_d32_h1_l2_ff48_gelu_pre.h5")
    if not os.path.exists(path):
        pytest.skip(f"no fixture {path}")
    f = fixture(h5py, path)
    encoder = kpe.Encoder(path, device="cpu")
    together = encoder.encode(f["x"], f["offsets"])
    o = f["offsets"]
    for s in range(len(o) - 1):
        alone = encoder.encode(f["x"][o[s]:o[s + 1]], np.array([0, o[s + 1] - o[s]]))
        assert alone["mu"].tobytes() == together["mu"][s:s + 1].tobytes()
        assert alone["logvar"].tobytes() == together["logvar"][s:s + 1].tobytes()


def test_bad_inputs_are_input_errors(h5py):
    actor = os.path.join(FIXTURES, "actor_d64_h2_l2_ff128_gelu_classes7.h5")
    if not os.path.exists(actor):
        pytest.skip(f"no fixture {actor}")
    f = fixture(h5py, actor)
    encoder = kpe.Encoder(actor, device="cpu")
    assert encoder.architecture == "actor" and encoder.device == "cpu"
    with pytest.raises(kpe.InputError, match="needs /labels"):
        encoder.encode(f["x"], f["offsets"])
    with pytest.raises(kpe.InputError, match="outside 0..6"):
        encoder.encode(f["x"], f["offsets"], np.full(len(f["offsets"]) - 1, 7))
    with pytest.raises(kpe.InputError, match="must start at 0"):
        encoder.encode(f["x"], f["offsets"] + 1, f["labels"])
    with pytest.raises(kpe.InputError, match="columns, but the encoder's input_dim is 15"):
        encoder.encode(f["x"][:, :4], f["offsets"], f["labels"])
    x = f["x"].copy()
    x[3, 2] = np.nan
    with pytest.raises(kpe.InputError, match="row 3 column 2 is not a finite number"):
        encoder.encode(x, f["offsets"], f["labels"])
    with pytest.raises(kpe.InputError, match="must be integers"):
        encoder.encode(f["x"], f["offsets"].astype(np.float64), f["labels"])
    with pytest.raises(kpe.InputError, match="missing group /encoder"):
        kpe.Encoder(os.path.join(os.environ.get("KPE_DECODE_FIXTURES", ""), "d32_h1_l1_relu_post.h5"))
