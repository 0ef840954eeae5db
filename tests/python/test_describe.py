"""kpe.describe against `kpe describe --json` on the same corpus."""
import json

import numpy as np
import pytest

import kpe


@pytest.mark.parametrize("criterion", ["sign", "amplitude", "adaptive"])
def test_describe_equals_cli(cli, tmp_path, criterion):
    cli("sample", "-o", tmp_path / "sample.h5", "--sequences", 3, "--seed", 9, "--min-frames", 90)
    expected = json.loads(cli("describe", tmp_path / "sample.h5", "--json", "--device", "cpu",
                              "--criterion", criterion, "--min-amplitude", "lop=0.05"))
    corpus = kpe.read_corpus(str(tmp_path / "sample.h5"))
    o = corpus["offsets"]
    for n in range(3):
        # The CLI extracts a corpus with indicators and measures its height.
        kp, indicators = kpe.extract(corpus["joints"][o[n]:o[n + 1]], indicators=True)
        d = kpe.describe(kp, indicators=indicators, criterion=criterion, min_amplitude={"lop": 0.05},
                         height=expected[n].get("height"))
        text = d.pop("text")
        want = dict(expected[n])
        del want["name"]
        assert d == want
        assert d["runs"] and all(r["frames"][1] - r["frames"][0] + 1 >= 5 for r in d["runs"])
        assert text.count("\n") == len(d["sentences"])
        if criterion != "sign":
            assert d["min_amplitude"]["lop"] == 0.05


def test_amplitude_needs_indicators():
    kp = np.zeros((60, 392), np.int8)
    kp[10:18, 0] = 1
    with pytest.warns(UserWarning, match="needs indicators"):
        d = kpe.describe(kp)
    assert d["criterion"] == "sign" and d["runs"][0]["amplitude"] is None
    indicators = np.zeros((60, 392), np.float32)
    indicators[10:18, 0] = 0.02  # 16 cm: above pp's 0.08 * 1.6 = 12.8 cm
    d = kpe.describe(kp, indicators=indicators)
    assert d["criterion"] == "amplitude" and abs(d["runs"][0]["amplitude"] - 0.16) < 1e-6
    assert kpe.describe(kp, indicators=indicators, height=2.5)["runs"] == []  # 20 cm needed
    with pytest.raises(kpe.Error, match="height"):
        kpe.describe(kp, indicators=indicators, height=-1.0)
    with pytest.raises(kpe.Error, match="min-amplitude"):
        kpe.describe(kp, indicators=indicators, min_amplitude={"hand": 1.0})


def test_min_run_and_fps_shape_the_runs():
    kp = np.zeros((60, 392), np.int8)
    kp[10:18, 0] = 1   # 8 frames
    kp[30:33, 1] = -1  # 3 frames
    d = kpe.describe(kp, fps=30.0, min_run=5, criterion="sign")
    assert [(r["column"], r["sign"], r["frames"]) for r in d["runs"]] == [(0, 1, [10, 17])]
    assert kpe.catalog()[0]["positive"] in d["text"]
    d = kpe.describe(kp, fps=10.0, min_run=3, criterion="sign")
    assert [(r["column"], r["frames"]) for r in d["runs"]] == [(0, [10, 17]), (1, [30, 32])]
    assert d["runs"][0]["seconds"][0] == 1.0
