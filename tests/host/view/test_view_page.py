"""`kpe view`'s page without a browser: what it embeds against independent
computations (the corpus's joints, the runs and differences of `kpe
extract`'s KP, the rows by brute force), names that try to break out of the
page, the limits that keep a large corpus's page small, and the refusals."""
import os

import numpy as np
import pytest

from viewer_support import page_data, read_corpus, run_kpe, write_corpus

h5py = pytest.importorskip("h5py")
TYPES = ["pp", "pdp", "prpp", "lop", "lap", "gvp"]


@pytest.fixture(scope="module")
def sample(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("view")
    run_kpe("sample", "-o", tmp / "sample.h5", "--sequences", 4, "--min-frames", 40, "--max-frames", 90, "--quiet")
    return tmp, tmp / "sample.h5"


def kp_of(tmp, corpus, name, indicators=False):
    out = tmp / (name + "-kp.h5")
    if not out.exists():
        run_kpe("extract", corpus, "-o", out, "--device", "cpu", "--indicators", "--quiet")
    with h5py.File(out) as f:
        offsets, catalog = f["offsets"][()], [p.decode() for p in f["phrases"][()]]
        kp = [f["kp"][offsets[n]:offsets[n + 1]] for n in range(len(offsets) - 1)]
        if indicators:
            return kp, catalog, [f["indicators"][offsets[n]:offsets[n + 1]] for n in range(len(offsets) - 1)]
        return kp, catalog


def largest_amplitude(column, indicator, kind, min_run=5):
    """The largest amplitude of the column's runs of at least min_run frames
    (engine/kpg/run_amplitude.h): |sum of the indicators| for the differenced
    types, the smallest |indicator| for the relations."""
    best, flat = 0.0, runs_of(column)
    for first, length in zip(flat[0::3], flat[1::3]):
        if length < min_run:
            continue
        values = indicator[first:first + length].astype(np.float64)
        size = abs(values.sum()) if kind in ("pp", "pdp", "lap", "gvp") else np.abs(values).min()
        best = max(best, size)
    return best


def runs_of(column):
    """Maximal runs of a nonzero value: [first, length, sign, ...]."""
    flat, start = [], 0
    for f in range(1, len(column) + 1):
        if f == len(column) or column[f] != column[start]:
            if column[start] != 0:
                flat += [start, f - start, int(column[start])]
            start = f
    return flat


def amplitude_of(kp, indicators, column, kind):
    return largest_amplitude(kp[:, column], indicators[:, column], kind)


def test_joints_runs_and_rows_are_those_of_the_corpus_and_its_kp(sample):
    tmp, corpus = sample
    run_kpe("view", corpus, "-o", tmp / "all.html")
    data = page_data((tmp / "all.html").read_text())
    joints, offsets, names = read_corpus(h5py, corpus)
    kp, catalog, indicators = kp_of(tmp, corpus, "sample", indicators=True)
    assert [m["name"] for m in data["motions"]] == names
    for n, m in enumerate(data["motions"]):
        # The sample is already in KP form (kp17, 30 fps, metres, z up): its joints, in mm.
        source = joints[offsets[n]:offsets[n + 1]]
        assert m["frames"] == m["shownFrames"] == len(source) == len(kp[n])
        np.testing.assert_allclose(np.array(m["joints"]).reshape(-1, 17, 3) / 1000, source, atol=5.01e-4)
        # Rows: phrases with a run of at least --min-run frames, by type, the
        # largest run amplitude first (ties in catalog order).
        longest = {c: max([r for r in runs_of(kp[n][:, c])[1::3]], default=0) for c in range(len(catalog))}
        expected = []
        for t in TYPES:
            columns = [c for c in range(len(catalog)) if catalog[c].startswith(t + ":") and longest[c] >= 5]
            amplitude = {c: largest_amplitude(kp[n][:, c], indicators[n][:, c], t) for c in columns}
            if columns:
                expected.append({"type": t, "columns": sorted(columns, key=lambda c: (-amplitude[c], c))})
        assert [g["type"] for g in m["rows"]] == [g["type"] for g in expected]
        for got, want in zip(m["rows"], expected):
            assert sorted(got["columns"]) == sorted(want["columns"])
            # Equal up to amplitudes within float rounding of each other (the
            # engine sums in double from float32 indicators, as NumPy does here).
            got_amplitudes = [amplitude_of(kp[n], indicators[n], c, got["type"]) for c in got["columns"]]
            assert all(a >= b - 1e-9 for a, b in zip(got_amplitudes, got_amplitudes[1:]))
            assert got_amplitudes == pytest.approx([amplitude_of(kp[n], indicators[n], c, got["type"]) for c in want["columns"]], abs=1e-9)
        for group in m["rows"]:
            for c in group["columns"]:
                assert m["runs"][str(c)] == runs_of(kp[n][:, c])
                assert data["phrases"][str(c)]["id"] == catalog[c]


def test_compare_marks_the_frames_whose_classes_differ(sample):
    tmp, corpus = sample
    joints, offsets, names = read_corpus(h5py, corpus)
    moved = joints.copy()
    moved[:, 13, 2] += 0.3 * np.sin(np.arange(len(joints)) / 7.0)  # the left wrist bobs
    write_corpus(h5py, tmp / "moved.h5", moved, offsets, names)
    run_kpe("view", corpus, "--compare", tmp / "moved.h5", "--name", names[2], "--name", names[0], "-o", tmp / "c.html")
    data = page_data((tmp / "c.html").read_text())
    a, _ = kp_of(tmp, corpus, "sample")
    b, _ = kp_of(tmp, tmp / "moved.h5", "moved")
    assert [m["name"] for m in data["motions"]] == [names[2], names[0]]
    differing = 0
    for m, n in zip(data["motions"], (2, 0)):
        np.testing.assert_allclose(np.array(m["other"]["joints"]).reshape(-1, 17, 3) / 1000,
                                   moved[offsets[n]:offsets[n + 1]], atol=5.01e-4)
        for group in m["rows"]:
            for c in group["columns"]:
                assert m["other"]["runs"][str(c)] == runs_of(b[n][:, c])
                expected = runs_of((a[n][:, c] != b[n][:, c]).astype(np.int8))
                assert m["diff"].get(str(c), []) == [v for i, v in enumerate(expected) if i % 3 != 2]
                differing += str(c) in m["diff"]
    assert differing > 0


def test_names_and_captions_cannot_break_out_of_the_page(tmp_path):
    hostile = ["</script><script>alert(1)</script>", "<!--", "a&b\u2028c", "</SCRIPT >"]
    joints = np.zeros((4 * 10, 17, 3), np.float32)
    joints[:, :, 2] = np.linspace(0, 1.7, 17)  # a standing column of joints
    joints[:, :, 0] += np.arange(40)[:, None] * 0.01
    write_corpus(h5py, tmp_path / "hostile.h5", joints, np.arange(0, 41, 10), hostile,
                 texts=["<img src=x onerror=alert(1)>"] * 4)
    run_kpe("view", tmp_path / "hostile.h5", "-o", tmp_path / "h.html")
    page = (tmp_path / "h.html").read_text()
    template = open(os.path.join(os.path.dirname(__file__), "../../../host/view/viewer.html")).read()
    # No element is closed, opened or commented out by the data: the page has the template's own.
    assert page.lower().count("</script") == template.lower().count("</script")
    assert page.count("<!--") == template.count("<!--")
    assert "<img" not in page
    data = page_data(page)
    assert [m["name"] for m in data["motions"]] == hostile[:2] + ["a&b\\u2028c", hostile[3]]
    assert data["motions"][0]["text"] == "<img src=x onerror=alert(1)>"


def test_a_large_corpus_is_limited(tmp_path):
    run_kpe("sample", "-o", tmp_path / "many.h5", "--sequences", 10000, "--min-frames", 4, "--max-frames", 12, "--quiet")
    run_kpe("view", tmp_path / "many.h5", "-o", tmp_path / "many.html")
    data = page_data((tmp_path / "many.html").read_text())
    assert data["sequences"] == 10000 and len(data["motions"]) == 50 and data["asked"] == 50
    run_kpe("view", tmp_path / "many.h5", "-o", tmp_path / "few.html", "--max-sequences", 3)
    assert len(page_data((tmp_path / "few.html").read_text())["motions"]) == 3


def test_the_frame_budget_cuts_a_sequence_and_leaves_the_rest_out(tmp_path):
    joints = np.random.default_rng(1).normal(0, 0.01, (120, 17, 3)).astype(np.float32) + np.linspace(0, 1.7, 17)[None, :, None]
    write_corpus(h5py, tmp_path / "c.h5", joints, [0, 40, 80, 120], ["a", "b", "c"])
    run_kpe("view", tmp_path / "c.h5", "-o", tmp_path / "c.html", "--max-frames", 60)
    data = page_data((tmp_path / "c.html").read_text())
    assert [(m["name"], m["frames"], m["shownFrames"]) for m in data["motions"]] == [("a", 40, 40), ("b", 40, 20)]
    assert data["asked"] == 3
    np.testing.assert_allclose(np.array(data["motions"][1]["joints"]).reshape(-1, 17, 3) / 1000, joints[40:60], atol=5.01e-4)
    # The frames shown have the phrases of the whole sequence: its 20th frame's
    # velocities come from its 21st, which is read but not shown.
    run_kpe("extract", tmp_path / "c.h5", "-o", tmp_path / "kp.h5", "--device", "cpu", "--quiet")
    with h5py.File(tmp_path / "kp.h5") as f:
        kp = f["kp"][40:60]
    m = data["motions"][1]
    for group in m["rows"]:
        for c in group["columns"]:
            assert m["runs"][str(c)] == runs_of(kp[:, c])


def test_refusals_are_one_line_and_leave_no_output(sample):
    tmp, corpus = sample
    kp_file = tmp / "sample-kp.h5"
    if not kp_file.exists():
        run_kpe("extract", corpus, "-o", kp_file, "--quiet")
    out = tmp / "refused.html"
    joints, offsets, names = read_corpus(h5py, corpus)
    write_corpus(h5py, tmp / "one.h5", joints[:offsets[1]], offsets[:2], names[:1])
    cases = [
        (["view", kp_file, "-o", out], "a KP file holds no joints"),
        (["view", corpus, "--name", "nope", "-o", out], "no sequence 'nope'"),
        (["view", corpus, "--compare", tmp / "sample.h5", "-o", corpus], "input"),
        (["view", corpus, "--compare", tmp / "one.h5", "-o", out], "one.h5: no sequence"),
    ]
    for args, words in cases:
        done = run_kpe(*args, ok=False)
        assert done.returncode != 0 and words in done.stderr, done.stderr
        assert done.stderr.count("\n") == 1, done.stderr
        assert not out.exists()
    out.write_text("kept")
    done = run_kpe("view", corpus, "-o", out, ok=False)
    assert done.returncode != 0 and out.read_text() == "kept"
    run_kpe("view", corpus, "-o", out, "--force")
    assert "kpe-data" in out.read_text()
