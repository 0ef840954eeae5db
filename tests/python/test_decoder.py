"""kpe.Decoder against `kpe decode` on the decoder fixtures."""
import os

import numpy as np
import pytest

import kpe
from conftest import DEVICES

FIXTURES = os.environ.get("KPE_DECODE_FIXTURES", "")


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("fixture", ["d32_h1_l1_relu_post.h5", "d128_h4_l2_relu_pre_classes.h5",
                                     "d256_h4_l1_ff1024_gelu_post_hml3d.h5"])
def test_decode_equals_cli(cli, h5py, tmp_path, device, fixture):
    path = os.path.join(FIXTURES, fixture)
    if not os.path.exists(path):
        pytest.skip(f"no fixture {path}")
    cli("decode", "--weights", path, "--latents", path, "-o", tmp_path / "out.h5", "--device", device, "--quiet")
    with h5py.File(path, "r") as f:
        z, lengths = f["z"][...], f["lengths"][...]
        y = f["y"][...] if "y" in f else None
    with h5py.File(tmp_path / "out.h5", "r") as f:
        expected = {k: f[k][...] for k in ("out", "offsets", "kp") if k in f}
    decoder = kpe.Decoder(path, device=device)
    result = decoder.decode(z, lengths, y)
    assert sorted(result) == sorted(expected)
    for k in expected:
        assert result[k].dtype == expected[k].dtype and result[k].tobytes() == expected[k].tobytes(), k
    # The weights stay loaded: a second call gives the same.
    assert decoder.decode(z, lengths, y)["out"].tobytes() == expected["out"].tobytes()


def test_kp_decoder_classes_follow_the_threshold(h5py, tmp_path):
    # A raw fixture relabelled as a KP decoder (the output attribute).
    source = os.path.join(FIXTURES, "d32_h1_l1_relu_post.h5")
    if not os.path.exists(source):
        pytest.skip(f"no fixture {source}")
    path = tmp_path / "kp_decoder.h5"
    path.write_bytes(open(source, "rb").read())
    with h5py.File(path, "r+") as f:
        f["decoder"].attrs["output"] = "kp"
        z, lengths = f["z"][...], f["lengths"][...]
    decoder = kpe.Decoder(str(path), device="cpu")
    assert decoder.output == "kp"
    result = decoder.decode(z, lengths, threshold=0.05)
    out = result["out"]
    assert np.array_equal(result["kp"], np.where(np.abs(out) < 0.05, 0, np.sign(out)).astype(np.int8))
    with pytest.raises(kpe.InputError):
        decoder.decode(z, np.zeros_like(lengths))
    with pytest.raises(kpe.UsageError):
        kpe.Decoder(source, device="cpu").decode(z, lengths, threshold=0.1)
