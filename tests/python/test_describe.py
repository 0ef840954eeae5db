"""kpe.describe against `kpe describe --json` on the same corpus."""
import json

import numpy as np

import kpe


def test_describe_equals_cli(cli, tmp_path):
    cli("sample", "-o", tmp_path / "sample.h5", "--sequences", 3, "--seed", 9, "--min-frames", 90)
    expected = json.loads(cli("describe", tmp_path / "sample.h5", "--json", "--device", "cpu"))
    corpus = kpe.read_corpus(str(tmp_path / "sample.h5"))
    o = corpus["offsets"]
    for n in range(3):
        # The CLI extracts a corpus with indicators, for the salience order.
        kp, indicators = kpe.extract(corpus["joints"][o[n]:o[n + 1]], indicators=True)
        d = kpe.describe(kp, indicators=indicators)
        text = d.pop("text")
        want = dict(expected[n])
        del want["name"]
        assert d == want
        assert d["runs"] and all(r["frames"][1] - r["frames"][0] + 1 >= 5 for r in d["runs"])
        assert text.count("\n") == len(d["sentences"])


def test_min_run_and_fps_shape_the_runs():
    kp = np.zeros((60, 392), np.int8)
    kp[10:18, 0] = 1   # 8 frames
    kp[30:33, 1] = -1  # 3 frames
    d = kpe.describe(kp, fps=30.0, min_run=5)
    assert [(r["column"], r["sign"], r["frames"]) for r in d["runs"]] == [(0, 1, [10, 17])]
    assert kpe.catalog()[0]["positive"] in d["text"]
    d = kpe.describe(kp, fps=10.0, min_run=3)
    assert [(r["column"], r["frames"]) for r in d["runs"]] == [(0, [10, 17]), (1, [30, 32])]
    assert d["runs"][0]["seconds"][0] == 1.0
