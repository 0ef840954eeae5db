"""kpe.catalog against the released catalog table; corpus files round trip
and read as h5py reads them."""
import os

import numpy as np
import pytest

import kpe
from conftest import ragged


def test_catalog_order_and_fields():
    catalog = kpe.catalog()
    assert len(catalog) == 392 and [p["column"] for p in catalog] == list(range(392))
    types = [p["type"] for p in catalog]
    assert types.count("gvp") == 3
    first = catalog[0]
    assert first["id"] == "pp:left_wrist:rl" and "left_wrist" in first["joints"]
    assert first["axis"] == "rl" and first["positive"] != first["negative"]
    assert all(p["axis"] is None for p in catalog if p["type"] in ("pdp", "lap"))
    table = os.path.join(os.environ.get("KPE_SHARED_DIR", ""), "kp-reference", "catalog-392.tsv")
    if os.path.exists(table):
        rows = [line.split("\t") for line in open(table).read().splitlines()[1:]]
        assert [r[1] for r in rows] == types


def test_write_then_read_round_trips(tmp_path):
    joints, offsets = ragged(np.random.default_rng(1), [12, 30], 24, scale=100.0)
    path = str(tmp_path / "c.h5")
    kpe.write_corpus(path, joints, offsets, ["walk", "run"], skeleton="smpl", fps=20.0, up_axis="y", units="cm",
                     texts=["a person walks", "a person runs"], sequence_fps=[20.0, 25.0])
    c = kpe.read_corpus(path)
    assert c["joints"].dtype == np.float32 and np.array_equal(c["joints"], joints)
    assert np.array_equal(c["offsets"], offsets) and c["names"] == ["walk", "run"]
    assert c["texts"] == ["a person walks", "a person runs"] and list(c["sequence_fps"]) == [20.0, 25.0]
    assert (c["skeleton"], c["fps"], c["up_axis"], c["units"]) == ("smpl", 20.0, "y", "cm")


def test_write_refuses_a_name_twice_and_nul_bytes(tmp_path):
    # Names are keys, and HDF5 strings end at a NUL: both are refused before
    # anything is written.
    joints, offsets = ragged(np.random.default_rng(2), [10, 10, 10], 17)
    path = tmp_path / "c.h5"
    with pytest.raises(kpe.InputError, match=r"'walk' is there twice \(entries 0 and 2\)"):
        kpe.write_corpus(str(path), joints, offsets, ["walk", "run", "walk"])
    with pytest.raises(kpe.InputError, match=r"sequence 1 \('r\\x00un'\) holds a NUL byte"):
        kpe.write_corpus(str(path), joints, offsets, ["walk", "r\0un", "jog"])
    assert list(tmp_path.iterdir()) == []


def test_read_equals_h5py(cli, h5py, tmp_path):
    cli("sample", "-o", tmp_path / "s.h5", "--sequences", 5)
    c = kpe.read_corpus(str(tmp_path / "s.h5"))
    with h5py.File(tmp_path / "s.h5", "r") as f:
        assert np.array_equal(c["joints"], f["joints"][...])
        assert np.array_equal(c["offsets"], f["offsets"][...])
        assert c["names"] == [n.decode() if isinstance(n, bytes) else n for n in f["names"][...]]
    assert c["texts"] is None or len(c["texts"]) == 5


def test_help_explains_the_arguments():
    doc = kpe.extract.__doc__
    for word in ("skeleton", "offsets", "device", "indicators", "threads", "float32"):
        assert word in doc
    assert "weights" in kpe.Decoder.__doc__ and "threshold" in kpe.Decoder.decode.__doc__
    assert all(d["device"] == "cpu" or d["device"].startswith("vulkan:") for d in kpe.devices())
    assert kpe.devices()[0]["device"] == "cpu"
