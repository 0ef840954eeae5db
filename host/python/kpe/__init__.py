"""Kinematic Phrases engine in-process: extraction, descriptions, KPG
evaluation, encoding and decoding over NumPy arrays (no files in between).

Errors raised by the engine are kpe.Error subclasses carrying its one-line
message: kpe.InputError and kpe.UsageError are also ValueErrors,
kpe.OutputError an OSError, kpe.DeviceError a RuntimeError.
"""
import json as _json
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
from kpe._kpe import _describe
from kpe import kpg  # noqa: F401

__all__ = [
    "Decoder", "DeviceError", "Encoder", "Error", "InputError", "JointSpace", "OutputError", "UsageError", "available",
    "catalog",
    "conform", "describe", "devices", "extract", "joints_from_representation", "kpg", "motion_representation",
    "read_corpus", "write_corpus",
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
