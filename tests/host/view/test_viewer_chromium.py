"""`kpe view`'s page in headless Chromium (Debian's chromium): it loads with no
error and fetches nothing, playing moves the playhead and the timeline's
cursor with it, a click on a timeline run jumps to the run's first frame,
the type filter hides its rows, and a screenshot shows the skeleton (both,
with --compare) where the page projected its joints.

The page's own test mode (#test) plays, pauses and clicks, and writes what
it saw into the DOM (chromium --dump-dom); the facts are checked here against
what the page cannot know: `kpe extract`'s KP file of the same corpus (the
run clicked), the corpus's rate (the frame counter), the pixels of a
screenshot. Skipped without chromium, but for CI=true, where that fails."""
import numpy as np
import pytest

from viewer_support import WINDOW, chromium, chromium_run, page_data, page_report, read_corpus, read_png, run_kpe, \
    write_corpus

FPS = 60.0  # the corpus's own rate, so that its frame counter differs from the timeline's 30 fps frames


@pytest.fixture(scope="module")
def viewed(tmp_path_factory):
    h5py = pytest.importorskip("h5py")
    chromium()
    tmp = tmp_path_factory.mktemp("viewer")
    run_kpe("sample", "-o", tmp / "sample.h5", "--sequences", 3, "--min-frames", 120, "--max-frames", 200, "--quiet")
    joints, offsets, names = read_corpus(h5py, tmp / "sample.h5")
    write_corpus(h5py, tmp / "corpus.h5", joints, offsets, names, fps=FPS)
    run_kpe("extract", tmp / "corpus.h5", "-o", tmp / "kp.h5", "--device", "cpu", "--quiet")
    run_kpe("view", tmp / "corpus.h5", "-o", tmp / "view.html")
    with h5py.File(tmp / "kp.h5") as f:
        kp = f["kp"][int(f["offsets"][0]):int(f["offsets"][1])]
    # The same motions beside a form whose left wrist bobs.
    moved = joints.copy()
    moved[:, 13, 2] += 0.3 * np.sin(np.arange(len(joints)) / 7.0)
    write_corpus(h5py, tmp / "moved.h5", moved, offsets, names, fps=FPS)
    run_kpe("view", tmp / "corpus.h5", "--compare", tmp / "moved.h5", "-o", tmp / "compare.html")
    return {"tmp": tmp, "page": tmp / "view.html", "kp": kp, "source_frames": int(offsets[1] - offsets[0]),
            "report": page_report(tmp, tmp / "view.html"), "data": page_data((tmp / "view.html").read_text()),
            "compare_page": tmp / "compare.html"}


def test_loads_without_error_or_fetch(viewed):
    r = viewed["report"]
    assert r["errors"] == []
    assert r["violations"] == []  # the Content-Security-Policy refused nothing: nothing was asked
    assert r["resources"] == []   # and nothing was loaded
    assert r["motions"] == 3


def test_cursor_follows_the_playhead(viewed):
    r = viewed["report"]
    start, first, second, paused = r["start"], r["first"], r["second"], r["paused"]
    assert start["frame"] == 0 and not start["playing"]
    assert first["playing"] and second["playing"] and not paused["playing"]
    assert 0 < first["frame"] < second["frame"]
    assert paused["frame"] == second["frame"]
    # The cursor stands at the middle of the playhead's frame column.
    for s in (start, first, second, paused):
        assert s["cursor"] == pytest.approx(r["label"] + (s["frame"] + 0.5) * r["cell"])


def test_timeline_click_jumps_to_the_run(viewed):
    r, kp = viewed["report"], viewed["kp"]
    click = r["click"]
    assert click["after"] == click["runFirst"] != click["before"]
    assert click["cursor"] == pytest.approx(r["label"] + (click["runFirst"] + 0.5) * r["cell"])
    # The run clicked is a maximal run of that sign in `kpe extract`'s KP of the sequence.
    column, first, length, sign = click["column"], click["runFirst"], click["runLength"], click["sign"]
    assert (kp[first:first + length, column] == sign).all()
    assert first == 0 or kp[first - 1, column] != sign
    assert first + length == len(kp) or kp[first + length, column] != sign
    # The counter speaks in the corpus's own frames: 60 fps, twice the timeline's.
    source = int(click["after"] / 30.0 * FPS)
    assert r["frameText"].startswith(f"frame {source} / {viewed['source_frames']} at 60 fps")


def test_type_filter_hides_its_rows(viewed):
    r, motion = viewed["report"], viewed["data"]["motions"][0]
    hidden = next(g for g in motion["rows"] if g["type"] == r["filter"]["type"])
    assert r["filter"]["before"] == [c for g in motion["rows"] for c in g["columns"]]
    assert r["filter"]["after"] == [c for g in motion["rows"] if g is not hidden for c in g["columns"]]


def screenshot(viewed, page, name):
    tmp = viewed["tmp"]
    shot = tmp / name
    done = chromium_run(tmp, page.as_uri() + "#test", f"--screenshot={shot}")
    assert done.returncode == 0, done.stderr
    return shot


def test_screenshot_shows_the_skeleton(viewed):
    r = viewed["report"]
    shot = screenshot(viewed, viewed["page"], "view.png")
    scene = r["scene"]
    near = pixel_test(shot, scene)
    color, background = rgb(scene["color"]), rgb(scene["background"])
    assert len(scene["joints"]) == 17
    # Every joint is drawn in the skeleton's colour where the page projected it...
    missing = [j["joint"] for j in scene["joints"] if not near(j["x"], j["y"], color, 2)]
    assert missing == []
    # ...on a background that is the page's own away from the skeleton: the
    # sky above it, a fifth of the scene's height from the top.
    top = min(j["y"] for j in scene["joints"])
    assert top > scene["height"] / 5
    for x in np.linspace(20, scene["width"] - 20, 9):
        assert near(x, 10, background, 0) and not near(x, 10, color, 3)


def test_compare_draws_both_skeletons(viewed):
    r = page_report(viewed["tmp"], viewed["compare_page"])
    assert r["errors"] == [] and r["violations"] == [] and r["resources"] == []
    assert r["click"]["after"] == r["click"]["runFirst"]
    scene = r["scene"]
    colors = sorted({j["color"] for j in scene["joints"]})
    assert len(scene["joints"]) == 34 and len(colors) == 2
    near = pixel_test(screenshot(viewed, viewed["compare_page"], "compare.png"), scene)
    # Each skeleton's joints in its own colour: side by side, they do not overlap.
    missing = [(j["color"], j["joint"]) for j in scene["joints"] if not near(j["x"], j["y"], rgb(j["color"]), 2)]
    assert missing == []
    # Overlaid, the pelvises (unmoved in the second corpus) coincide; beside, a metre apart.
    def pelvises(joints):
        return [(j["x"], j["y"]) for j in joints if j["joint"] == 0]
    (ax, ay), (bx, by) = pelvises(r["overlay"])
    assert abs(ax - bx) < 0.01 and abs(ay - by) < 0.01
    (ax, ay), (bx, by) = pelvises(scene["joints"])
    assert abs(ax - bx) > 20


def rgb(color):
    return np.array([int(color[i:i + 2], 16) for i in (1, 3, 5)])


def pixel_test(shot, scene):
    """near(x, y, color, radius): whether a pixel of `color` (within 40 of it
    summed over the channels) lies within `radius` pixels of scene point (x, y)."""
    assert scene["top"] + scene["cssWidth"] * scene["height"] / scene["width"] < WINDOW[1]
    pixels = read_png(shot, rows=int(scene["top"] + scene["height"] + 2))
    scale = scene["cssWidth"] / scene["width"]

    def near(x, y, reference, radius):
        px, py = int(round(scene["left"] + x * scale)), int(round(scene["top"] + y * scale))
        patch = pixels[py - radius:py + radius + 1, px - radius:px + radius + 1].reshape(-1, 3)
        return np.abs(patch - reference).sum(axis=1).min() < 40

    return near
