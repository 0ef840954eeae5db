"""kpe.view: the page of `kpe view`, for a corpus file (the same bytes as the
CLI's) or for arrays, written when asked, shown inline by Jupyter."""
import html
import json
import re

import numpy as np
import pytest

import kpe


def page_data(page):
    m = re.search(r'<script id="kpe-data" type="application/json">(.*?)</script>', page, re.S)
    return json.loads(m.group(1))


def walking(frames, phase=0.0):
    """A kp17 stick figure in KP form whose left wrist swings."""
    t = np.arange(frames)[:, None]
    joints = np.zeros((frames, 17, 3), np.float32)
    joints[:, :, 2] = np.linspace(0.1, 1.7, 17)
    joints[:, :, 0] = 0.02 * t
    joints[:, 13, 1] = 0.3 * np.sin(t[:, 0] / 5.0 + phase)
    return joints


def test_a_corpus_file_gives_the_cli_page(cli, tmp_path):
    cli("sample", "-o", tmp_path / "s.h5", "--sequences", 3, "--quiet")
    cli("view", tmp_path / "s.h5", "--name", "walk_2", "-o", tmp_path / "cli.html")
    v = kpe.view(tmp_path / "s.h5", tmp_path / "py.html", names=["walk_2"])
    assert v.html == (tmp_path / "cli.html").read_text() == (tmp_path / "py.html").read_text()
    assert v.path == str(tmp_path / "py.html")
    with pytest.raises(kpe.OutputError):
        kpe.view(tmp_path / "s.h5", tmp_path / "py.html")
    kpe.view(tmp_path / "s.h5", tmp_path / "py.html", force=True)
    with pytest.raises(kpe.InputError, match="no sequence 'walk_9'"):
        kpe.view(tmp_path / "s.h5", names=["walk_9"])


def test_arrays_are_viewed_and_compared():
    motions = [walking(60), walking(45, 1.0)]
    changed = [m.copy() for m in motions]
    changed[1][:, 13, 2] += 0.4  # the left wrist above the head
    v = kpe.view(motions, compare=changed, names=["a", "b"])
    data = page_data(v.html)
    assert [m["name"] for m in data["motions"]] == ["a", "b"]
    for m, source, other in zip(data["motions"], motions, changed):
        np.testing.assert_allclose(np.array(m["joints"]).reshape(-1, 17, 3) / 1000, source, atol=5.01e-4)
        np.testing.assert_allclose(np.array(m["other"]["joints"]).reshape(-1, 17, 3) / 1000, other, atol=5.01e-4)
    assert data["motions"][0]["diff"] == {}
    assert data["motions"][1]["diff"] != {}


def test_jupyter_shows_the_page_in_a_sandboxed_frame():
    v = kpe.view(walking(40))
    frame = v._repr_html_()
    assert frame.startswith('<iframe sandbox="allow-scripts"')
    srcdoc = re.search(r'srcdoc="([^"]*)"', frame).group(1)
    assert html.unescape(srcdoc) == v.html
