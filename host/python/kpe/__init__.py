"""Kinematic Phrases engine in-process: extraction, descriptions, KPG
evaluation, encoding and decoding over NumPy arrays (no files in between).

Errors raised by the engine are kpe.Error subclasses carrying its one-line
message: kpe.InputError and kpe.UsageError are also ValueErrors,
kpe.OutputError an OSError, kpe.DeviceError a RuntimeError.
"""
import json as _json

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
from kpe._kpe import _describe, _find
from kpe import kpg  # noqa: F401

__all__ = [
    "Decoder", "DeviceError", "Encoder", "Error", "InputError", "JointSpace", "OutputError", "UsageError", "available",
    "catalog",
    "conform", "describe", "devices", "extract", "find", "joints_from_representation", "kpg", "motion_representation",
    "read_corpus", "write_corpus",
]


def describe(kp, fps=30.0, min_run=5, *, indicators=None, skeleton="kp17", profile="paper"):
    """One KP sequence (int8 [frames, 392]) in words, as `kpe describe` gives it.

    kp: any dtype holding only -1, 0 and 1 exactly (another value, 0.5 or 7,
    is a kpe.InputError naming its frame and column);
    fps: the frame rate of kp (30 for kpe.extract's output); min_run: frames a
    sign must last to count as a run (>= 1); indicators: float32 [frames, 392]
    for the magnitudes that order phrases by salience; skeleton: phrases it
    cannot express are left out; profile: the catalog kp was extracted with.

    Returns {"frames", "fps", "runs": [{"phrase", "column", "sign", "text",
    "frames": [first, last], "seconds": [start, end], "magnitude"}],
    "sentences": [{"frames", "seconds", "phrases"}], "text"}: the dicts of
    `kpe describe --json` and the text it prints.
    """
    report, text = _describe(kp, fps, min_run, indicators, skeleton, profile)
    motion = _json.loads(report)[0]
    del motion["name"]
    motion["text"] = text
    return motion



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