"""kpe.find against `kpe find --json` on the same file, and against runs
counted here with NumPy from the KP that h5py reads."""
import json

import numpy as np
import pytest

import kpe


@pytest.fixture(scope="module")
def kp_file(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("find")
    cli("sample", "-o", d / "sample.h5", "--sequences", 6, "--seed", 4, "--min-frames", 90)
    cli("extract", d / "sample.h5", "-o", d / "kp.h5", "--indicators", "--device", "cpu", "-q")
    return d / "kp.h5"


def runs_of(column, sign, min_run):
    """(first, last) of every maximal run of `sign` at least min_run long."""
    out, f = [], 0
    while f < len(column):
        e = f
        while e < len(column) and column[e] == column[f]:
            e += 1
        if column[f] == sign and e - f >= min_run:
            out.append((f, e - 1))
        f = e
    return out


def test_find_equals_cli(cli, kp_file):
    for query in ["left wrist moves upwards twice", "pp:left_wrist:ud+ & gvp:fb+",
                  "left knee moves upwards then downwards"]:
        for criterion in ["sign", "amplitude", "adaptive"]:
            expected = json.loads(cli("find", kp_file, query, "--json", "--criterion", criterion))
            assert kpe.find(kp_file, query, criterion=criterion) == expected
            assert kpe.find(kp_file, query, criterion=criterion, index=False) == expected


def test_find_against_runs_counted_here(h5py, kp_file):
    column = [p["id"] for p in kpe.catalog()].index("pp:left_wrist:ud")
    with h5py.File(kp_file, "r") as f:
        kp, offsets = f["kp"][:], f["offsets"][:]
        names = [n.decode() if isinstance(n, bytes) else n for n in f["names"][:]]
    expected = [(names[n], a, b) for n in range(len(names))
                for a, b in runs_of(kp[offsets[n]:offsets[n + 1], column], 1, 3)]
    found = kpe.find(kp_file, "pp:left_wrist:ud+", criterion="sign", min_run=3)
    assert [(m["name"], m["first"], m["last"]) for m in found] == expected
    assert len(expected) > 5
    m = found[0]
    assert list(m) == ["name", "first", "last", "seconds", "amplitude"]
    assert m["seconds"] == [pytest.approx(m["first"] / 30), pytest.approx((m["last"] + 1) / 30)]
    assert m["amplitude"] > 0
    assert kpe.find(kp_file, "pp:left_wrist:ud+", criterion="sign", min_run=3, limit=2) == found[:2]


def test_min_amplitude_filters(kp_file):
    every = kpe.find(kp_file, "left wrist moves upwards", criterion="sign")
    large = kpe.find(kp_file, "left wrist moves upwards", min_amplitude={"pp": 0.1})
    assert large and len(large) < len(every)
    assert all(m["amplitude"] >= 0.1 for m in large)
    # Each large one is a sign run too.
    assert all(any(s["name"] == m["name"] and s["first"] == m["first"] for s in every) for m in large)


def test_refusals(kp_file):
    with pytest.raises(kpe.InputError, match="not a query: 'left wrist flies'"):
        kpe.find(kp_file, "left wrist flies")
    with pytest.raises(kpe.InputError, match="did you mean 'pp:left_wrist:ud\\+'"):
        kpe.find(kp_file, "pp:left_wrist:ux+")
    with pytest.raises(kpe.Error, match="limit 0"):
        kpe.find(kp_file, "gvp:fb+", limit=0)
    with pytest.raises(kpe.Error, match="no-such.h5"):
        kpe.find(str(kp_file) + ".no-such.h5", "gvp:fb+")
