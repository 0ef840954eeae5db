"""The encoder fixtures (tests/data/encode, made by the reference projects'
classes) against encoder_reference.py, a float64 numpy evaluation from
their /encoder group alone: the names, attributes and values the exporter
wrote say what the class computed. The VAE fixtures' /decoder, run by
`kpe decode` (KPE_BINARY) on /expected_mu, gives /expected_reconstruction.
(CTest: skipped, 77, without h5py, numpy or pytest in /usr/bin/python3.)"""
import glob
import os
import subprocess

import pytest

h5py = pytest.importorskip("h5py")
np = pytest.importorskip("numpy")

from encoder_reference import encode_one, read_encoder  # noqa: E402

FOLDER = os.path.join(os.path.dirname(__file__), "..", "data", "encode")
FIXTURES = sorted(glob.glob(os.path.join(FOLDER, "*.h5")))
ATTRIBUTES = {"architecture", "d_model", "nhead", "num_layers", "dim_feedforward", "input_dim", "activation",
              "norm_first", "layer_norm_eps", "input_kind"}


def names(paths):
    return [os.path.splitext(os.path.basename(p))[0] for p in paths]


def test_every_architecture_has_fixtures():
    architectures = {}
    for path in FIXTURES:
        with h5py.File(path) as f:
            a = f["encoder"].attrs["architecture"]
            architectures.setdefault(a.decode() if isinstance(a, bytes) else a, []).append(path)
    assert {k: len(v) >= 2 for k, v in architectures.items()} == {"temos": True, "tmr": True, "actor": True,
                                                                  "mld": True}


def test_lengths_run_from_1_to_300_frames_within_a_batch():
    for path in FIXTURES:
        with h5py.File(path) as f:
            lengths = np.diff(f["offsets"][()])
            assert lengths.max() >= 120 and lengths.min() <= 5 and len(lengths) >= 3, path
    everything = np.concatenate([np.diff(h5py.File(p, "r")["offsets"][()]) for p in FIXTURES])
    assert everything.min() == 1 and everything.max() == 300


@pytest.mark.parametrize("path", FIXTURES, ids=names(FIXTURES))
def test_the_layout_is_the_contracts(path):
    with h5py.File(path) as f:
        tensors, attrs = read_encoder(f["encoder"])
        assert set(attrs) == ATTRIBUTES
        offsets = f["offsets"][()]
        count = len(offsets) - 1
        assert f["x"].dtype == np.float32 and f["x"].shape == (offsets[-1], attrs["input_dim"])
        assert offsets.dtype == np.int64 and offsets[0] == 0 and (np.diff(offsets) >= 1).all()
        assert len(f["names"]) == count
        assert ("labels" in f) == (attrs["architecture"] == "actor")
        assert f["expected_mu"].shape == (count, attrs["d_model"])
        assert ("expected_logvar" in f) == ("logvar_token" in tensors or attrs["architecture"] == "mld")
        if "decoder" in f:
            assert (f["lengths"][()] == np.diff(offsets)).all()
            assert f["expected_reconstruction"].shape == (offsets[-1], f["decoder"].attrs["output_dim"])


@pytest.mark.parametrize("path", FIXTURES, ids=names(FIXTURES))
def test_mu_and_logvar_are_what_the_encoder_group_computes(path):
    with h5py.File(path) as f:
        tensors, attrs = read_encoder(f["encoder"])
        x, offsets = f["x"][()].astype(np.float64), f["offsets"][()]
        labels = f["labels"][()] if "labels" in f else [None] * (len(offsets) - 1)
        for s in range(len(offsets) - 1):
            mu, logvar = encode_one(tensors, attrs, x[offsets[s]:offsets[s + 1]], labels[s])
            np.testing.assert_allclose(mu, f["expected_mu"][s], rtol=0, atol=2e-6, err_msg=f"mu of sequence {s}")
            if "expected_logvar" in f:
                np.testing.assert_allclose(logvar, f["expected_logvar"][s], rtol=0, atol=2e-6,
                                           err_msg=f"logvar of sequence {s}")
            else:
                assert logvar is None


VAES = [p for p in FIXTURES if "decoder" in h5py.File(p, "r")]


@pytest.mark.parametrize("path", VAES, ids=names(VAES))
def test_kpe_decode_of_mu_is_the_reconstruction(path, tmp_path):
    kpe = os.environ.get("KPE_BINARY")
    if not kpe:
        pytest.skip("KPE_BINARY (the kpe to run) is not set")
    with h5py.File(path) as f, h5py.File(tmp_path / "z.h5", "w") as z:
        z["z"], z["lengths"] = f["expected_mu"][()], f["lengths"][()]
        expected = f["expected_reconstruction"][()]
    subprocess.run([kpe, "decode", "--weights", path, "--latents", str(tmp_path / "z.h5"), "-o",
                    str(tmp_path / "out.h5"), "--device", "cpu"], check=True, capture_output=True)
    with h5py.File(tmp_path / "out.h5") as out:
        np.testing.assert_allclose(out["out"][()], expected, rtol=0, atol=1e-4)
