"""Shared pieces of the viewer tests: the built kpe (KPE_CLI), corpora written
with h5py, the page's embedded data, and headless Chromium."""
import html
import json
import os
import re
import shutil
import subprocess

import pytest


def kpe_binary():
    path = os.environ.get("KPE_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("KPE_CLI does not name the built kpe command")
    return path


def run_kpe(*args, ok=True):
    done = subprocess.run([kpe_binary(), *map(str, args)], capture_output=True, text=True)
    if ok:
        assert done.returncode == 0, f"kpe {' '.join(map(str, args))}: {done.stderr}"
    return done


def write_corpus(h5py, path, joints, offsets, names, fps=30.0, skeleton="kp17", texts=None):
    """A corpus in the layout of host/hdf5/corpus_file.h, as an h5py script writes it."""
    with h5py.File(path, "w") as f:
        f["joints"] = joints
        f["offsets"] = offsets
        f.create_dataset("names", data=names, dtype=h5py.string_dtype())
        if texts is not None:
            f.create_dataset("texts", data=texts, dtype=h5py.string_dtype())
        f.attrs["skeleton"] = skeleton
        f.attrs["fps"] = fps


def read_corpus(h5py, path):
    with h5py.File(path) as f:
        return f["joints"][()], f["offsets"][()], [n.decode() for n in f["names"][()]]


def page_data(page):
    """The JSON the page embeds, parsed."""
    start = page.index('<script id="kpe-data" type="application/json">') + len('<script id="kpe-data" type="application/json">')
    return json.loads(page[start:page.index("</script>", start)])


def chromium():
    """Debian's chromium, or a skip; under CI (any value) its absence fails."""
    path = os.environ.get("KPE_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    if path:
        return path
    if os.environ.get("CI"):
        pytest.fail("chromium is not installed (apt-get install chromium; .ci/setup installs it)")
    pytest.skip("chromium is not installed")


WINDOW = (1280, 1400)


def chromium_run(tmp_path, url, *extra):
    """chromium --headless on `url` for 5 s of virtual time (the page's timers
    run on it, so the run is the same on a slow machine), with a profile of
    its own."""
    args = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--no-first-run",
            "--disable-extensions", "--disable-dev-shm-usage", "--force-device-scale-factor=1", f"--window-size={WINDOW[0]},{WINDOW[1]}",
            f"--user-data-dir={tmp_path / 'chromium-profile'}", "--virtual-time-budget=5000", *extra, url]
    return subprocess.run(args, capture_output=True, text=True, timeout=120)


def page_report(tmp_path, page_path):
    """What the page's #test mode wrote into #kpe-test (chromium --dump-dom)."""
    done = chromium_run(tmp_path, page_path.as_uri() + "#test", "--dump-dom")
    assert done.returncode == 0, done.stderr
    m = re.search(r'<pre id="kpe-test"[^>]*>(.*?)</pre>', done.stdout, re.S)
    assert m and m.group(1), f"no test report in the page's DOM:\n{done.stdout[-2000:]}"
    return json.loads(html.unescape(m.group(1)))


def read_png(path, rows=None):
    """The first `rows` rows (all by default) of an 8-bit RGB or RGBA,
    non-interlaced PNG (what Chromium's --screenshot writes) as a NumPy array
    [rows, width, 3]; no imaging library."""
    import struct
    import zlib

    import numpy as np

    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, color, _, _, interlace = header
    assert depth == 8 and color in (2, 6) and interlace == 0, f"unsupported PNG: {header}"
    bpp = 3 if color == 2 else 4
    stride = width * bpp
    raw = zlib.decompress(idat)
    rows = height if rows is None else min(rows, height)
    prior = bytearray(stride)
    out = []
    for y in range(rows):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if kind == 1:
            for x in range(bpp, stride):
                line[x] = (line[x] + line[x - bpp]) & 255
        elif kind == 2:
            for x in range(stride):
                line[x] = (line[x] + prior[x]) & 255
        elif kind == 3:
            for x in range(stride):
                left = line[x - bpp] if x >= bpp else 0
                line[x] = (line[x] + ((left + prior[x]) >> 1)) & 255
        elif kind == 4:
            for x in range(stride):
                a = line[x - bpp] if x >= bpp else 0
                b = prior[x]
                c = prior[x - bpp] if x >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out.append(bytes(line))
        prior = line
    return np.frombuffer(b"".join(out), np.uint8).reshape(rows, width, bpp)[:, :, :3]
