"""Kinematic Phrases engine in-process: extraction, descriptions, KPG
evaluation, encoding and decoding over NumPy arrays (no files in between).

Errors raised by the engine are kpe.Error subclasses carrying its one-line
message: kpe.InputError and kpe.UsageError are also ValueErrors,
kpe.OutputError an OSError, kpe.DeviceError a RuntimeError.
"""
import html as _html
import json as _json
import os as _os
import tempfile as _tempfile
import warnings as _warnings

from kpe._kpe import (  # noqa: F401  (the public API)
    Decoder,
    DeviceError,
    Encoder,
    Error,
    InputError,
    JointSpace,
    OutputError,
    UsageError,
    __version__,
    available,
    catalog,
    conform,
    devices,
    extract,
    joints_from_representation,
    motion_representation,
    read_corpus,
    write_corpus,
)
from kpe._kpe import _describe, _find, _view
from kpe import kpg  # noqa: F401

__all__ = [
    "Decoder", "DeviceError", "Encoder", "Error", "InputError", "JointSpace", "OutputError", "UsageError", "available",
    "catalog",
    "conform", "describe", "devices", "extract", "find", "joints_from_representation", "kpg", "motion_representation",
    "read_corpus", "view", "View", "write_corpus",
]


def describe(kp, fps=30.0, min_run=5, *, indicators=None, skeleton="kp17", profile="paper",
             criterion="amplitude", min_amplitude=None, height=None):
    """One KP sequence (int8 [frames, 392]) in words, as `kpe describe` gives it.

    kp: any dtype holding only -1, 0 and 1 exactly (another value, 0.5 or 7,
    is a kpe.InputError naming its frame and column);
    fps: the frame rate of kp (30 for kpe.extract's output); min_run: frames a
    sign must last to count as a run (>= 1); indicators: float32 [frames, 392]
    for the amplitudes and magnitudes; skeleton: phrases it cannot express are
    left out; profile: the catalog kp was extracted with.
    criterion: "sign", "amplitude" (default) or "adaptive", as `kpe describe
    --criterion`; the amplitude criteria need indicators: without them the
    description is under sign, with a warning. min_amplitude: {type: metres
    (radians for lap)} replacing the defaults, as --min-amplitude; height: the
    body's standing height in metres that the defaults scale with (None: 1.6,
    as for a KP file; `kpe describe` of a corpus measures it).

    Returns {"frames", "fps", "criterion", ["height", "min_amplitude"],
    "runs": [{"phrase", "column", "sign", "text", "frames": [first, last],
    "seconds": [start, end], "magnitude", "amplitude"}], "sentences":
    [{"frames", "seconds", "phrases"}], "text"}: the dicts of `kpe describe
    --json` and the text it prints.
    """
    if indicators is None and criterion != "sign":
        _warnings.warn(f"kpe.describe: criterion {criterion!r} needs indicators; described under 'sign'",
                       stacklevel=2)
    minimums = [f"{t}={v!r}" for t, v in (min_amplitude or {}).items()]
    report, text = _describe(kp, fps, min_run, indicators, skeleton, profile, criterion, minimums,
                             None if height is None else float(height))
    motion = _json.loads(report)[0]
    del motion["name"]
    motion["text"] = text
    return motion


class View:
    """A `kpe view` page (self-contained HTML: no network, no files beside
    it). `html` is the page; `path` the file it was written to, or None. In
    Jupyter it shows inline, in a sandboxed iframe (scripts only)."""

    def __init__(self, html, path=None, height=900):
        self.html, self.path, self.height = html, path, height

    def _repr_html_(self):
        return ('<iframe sandbox="allow-scripts" style="width:100%;height:' + str(int(self.height)) +
                'px;border:1px solid #ddd" srcdoc="' + _html.escape(self.html, quote=True) + '"></iframe>')

    def __repr__(self):
        return "kpe.View(" + (repr(self.path) if self.path else str(len(self.html)) + " bytes") + ")"


def _corpus_path(motion, folder, name, skeleton, fps, up_axis, names):
    """A corpus path as given, or arrays ([T, J, 3], or a list of them) written
    to a corpus in `folder`."""
    if isinstance(motion, (str, bytes, _os.PathLike)):
        return _os.fspath(motion)
    import numpy as np
    one = isinstance(motion, np.ndarray) or not isinstance(motion, (list, tuple))
    arrays = [np.asarray(motion)] if one else [np.asarray(m) for m in motion]
    path = _os.path.join(folder, name)
    offsets = np.cumsum([0] + [len(a) for a in arrays])
    write_corpus(path, np.concatenate(arrays).astype(np.float32, copy=False), offsets,
                 names if names is not None else [str(n) for n in range(len(arrays))],
                 skeleton=skeleton, fps=fps, up_axis=up_axis)
    return path


def view(motion, output=None, *, names=None, compare=None, force=False, skeleton="kp17", fps=30.0, up_axis="z",
         max_sequences=50, max_frames=18000, min_run=5, profile="paper", threads=None):
    """The page of `kpe view` (docs/viewer.md): the skeleton in 3D with its KP
    timeline and description, phrases extracted on the CPU.

    motion: a corpus file, or joints [T, J, 3] or a list of them (written to a
    temporary corpus with skeleton, fps and up_axis; their names are "0",
    "1", ... unless `names` is given with as many names); names: the
    sequences to show (of a corpus file; default the first max_sequences);
    compare: a second corpus file or arrays of the same sequences, shown
    beside them with the phrases that differ marked; output: also write the
    page there (atomically; an existing file only with force=True).

    Returns a kpe.View: its `html`, shown inline by Jupyter.
    """
    with _tempfile.TemporaryDirectory(prefix="kpe-view-") as folder:
        given = names if isinstance(motion, (str, bytes, _os.PathLike)) else None
        arrays_names = None if given is not None else names
        path = _corpus_path(motion, folder, "motion.h5", skeleton, fps, up_axis, arrays_names)
        other = None if compare is None else _corpus_path(compare, folder, "compare.h5", skeleton, fps, up_axis,
                                                          arrays_names)
        html = _view(path, list(given or []), other, None if output is None else _os.fspath(output), force,
                     max_sequences, max_frames, min_run, profile, threads)
    return View(html, None if output is None else _os.fspath(output))

def find(path, query, *, criterion="amplitude", min_amplitude=None, min_run=5, limit=None, device="auto",
         profile="paper", threshold=None, index=True):
    """Where `query` holds in a KP file or a motion corpus, as `kpe find --json` lists it.

    query: a KPG prompt ("left wrist moves upwards twice", "A then B",
    "A. Simultaneously, B") or phrase names with a sign joined by '&'
    ("pp:left_wrist:ud+ & lap:left_arm-"); criterion: "sign", "amplitude"
    or "adaptive" (a KP file without /indicators is judged by sign);
    min_amplitude: {"pp": 0.05, ...}, metres (radians for lap); limit: at
    most that many matches, the first; device, profile, threshold: how a
    corpus is extracted; index: False scans the input without reading or
    writing its run index (PATH.kpindex, docs/find.md).

    Returns [{"name", "first", "last", "seconds": [start, end],
    "amplitude"}], one per match, in file order then time order.
    """
    settings = [f"{t}={v!r}" for t, v in (min_amplitude or {}).items()]
    return _json.loads(_find(str(path), query, criterion, settings, min_run, -1 if limit is None else limit, device,
                             profile, threshold, index))
