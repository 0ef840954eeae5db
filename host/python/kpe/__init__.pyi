import os
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from kpe import kpg as kpg

__version__: str

class Error(Exception): ...
class UsageError(Error, ValueError): ...
class InputError(Error, ValueError): ...
class OutputError(Error, OSError): ...
class DeviceError(Error, RuntimeError): ...

Joints = Union[npt.ArrayLike, Sequence[npt.ArrayLike]]

Rates = Union[float, Sequence[float], npt.ArrayLike]  # one number, or one per sequence

def extract(
    joints: Joints,  # [T, J, 3], ragged [F, J, 3] with offsets, a list of [T, J, 3], or padded [B, T, J, 3] with lengths
    *,
    skeleton: Optional[str] = None,  # None: from the joint count, as `kpe import` takes arrays
    fps: Rates = 30.0,
    up_axis: str = "z",
    units: str = "m",
    offsets: Optional[npt.ArrayLike] = None,  # an integer dtype: a float one is refused (kpe.InputError)
    lengths: Optional[npt.ArrayLike] = None,  # [B] integers, each 1..T, for a padded batch
    profile: str = "paper",
    threshold: Optional[float] = None,
    device: str = "auto",
    indicators: bool = False,
    return_offsets: bool = False,  # also the KP offsets, int64 [N + 1]
    threads: Optional[int] = None,  # at most 1,024; one the system cannot start: kpe.DeviceError
) -> Union[
    npt.NDArray[np.int8],
    tuple[npt.NDArray[np.int8], npt.NDArray[np.float32]],  # indicators=True
    tuple[npt.NDArray[np.int8], npt.NDArray[np.int64]],  # return_offsets=True
    tuple[npt.NDArray[np.int8], npt.NDArray[np.float32], npt.NDArray[np.int64]],  # both
]: ...
def conform(
    joints: Joints,  # as for extract
    *,
    skeleton: Optional[str] = None,
    fps: Rates = 30.0,
    up_axis: str = "z",
    units: str = "m",
    offsets: Optional[npt.ArrayLike] = None,
    lengths: Optional[npt.ArrayLike] = None,
    names: Optional[Sequence[str]] = None,
    threads: Optional[int] = None,
) -> dict[str, Any]: ...  # "joints" float32 [F30, 17, 3], "offsets" int64 [N + 1], "skeleton"
def motion_representation(
    joints: npt.ArrayLike,  # KP form [F30, 17, 3] at 30 fps
    offsets: Optional[npt.ArrayLike] = None,
    *,
    skeleton: str = "kp17",
    names: Optional[Sequence[str]] = None,
) -> dict[str, Any]: ...  # "features" float32 [F15, 51], "offsets" [N + 1], "rotation" [N], "translation" [N, 3]
def joints_from_representation(
    features: npt.ArrayLike,  # [F15, 51]
    offsets: npt.ArrayLike,
    rotation: npt.ArrayLike,  # [N]
    translation: npt.ArrayLike,  # [N, 3]
    *,
    skeleton: str = "kp17",
) -> npt.NDArray[np.float32]: ...  # world joints [F15, 17, 3]
def catalog(*, profile: str = "paper") -> list[dict[str, Any]]: ...
def available(skeleton: str, *, profile: str = "paper") -> npt.NDArray[np.bool_]: ...
def describe(
    kp: npt.ArrayLike,  # only -1, 0 and 1, exactly (another value: kpe.InputError)
    fps: float = 30.0,
    min_run: int = 5,
    *,
    indicators: Optional[npt.ArrayLike] = None,
    skeleton: str = "kp17",
    profile: str = "paper",
    criterion: str = "amplitude",  # "sign", "amplitude" or "adaptive"
    min_amplitude: Optional[dict[str, float]] = None,  # {type: metres, radians for lap}
    height: Optional[float] = None,  # metres; None: 1.6
) -> dict[str, Any]: ...
def find(
    path: str,
    query: str,
    *,
    criterion: str = "amplitude",
    min_amplitude: Optional[dict[str, float]] = None,
    min_run: int = 5,
    limit: Optional[int] = None,
    device: str = "auto",
    profile: str = "paper",
    threshold: Optional[float] = None,
    index: bool = True,
) -> list[dict[str, Any]]: ...  # {"name", "first", "last", "seconds": [start, end], "amplitude"}
def devices() -> list[dict[str, str]]: ...

class View:
    html: str
    path: Optional[str]
    height: int
    def __init__(self, html: str, path: Optional[str] = None, height: int = 900) -> None: ...
    def _repr_html_(self) -> str: ...

def view(
    motion: Union[str, "os.PathLike[str]", Joints],  # a corpus file, or joints [T, J, 3] (or a list of them)
    output: Optional[Union[str, "os.PathLike[str]"]] = None,
    *,
    names: Optional[Sequence[str]] = None,
    compare: Optional[Union[str, "os.PathLike[str]", Joints]] = None,
    force: bool = False,
    skeleton: str = "kp17",
    fps: float = 30.0,
    up_axis: str = "z",
    max_sequences: int = 50,
    max_frames: int = 18000,
    min_run: int = 5,
    profile: str = "paper",
    threads: Optional[int] = None,
) -> View: ...
def read_corpus(path: str) -> dict[str, Any]: ...  # "rates": float64 [N], each sequence's fps
def write_corpus(
    path: str,
    joints: npt.ArrayLike,
    offsets: Optional[npt.ArrayLike] = None,
    names: Optional[Sequence[str]] = None,
    *,
    skeleton: str = "kp17",
    fps: float = 30.0,
    up_axis: str = "z",
    units: str = "m",
    texts: Optional[Sequence[str]] = None,
    sequence_fps: Optional[npt.ArrayLike] = None,
    force: bool = False,
) -> None: ...

class Encoder:
    def __init__(self, weights_path: str, *, device: str = "auto", threads: Optional[int] = None) -> None: ...
    @property
    def device(self) -> str: ...
    @property
    def architecture(self) -> str: ...
    def encode(
        self,
        x: npt.ArrayLike,
        offsets: npt.ArrayLike,
        labels: Optional[npt.ArrayLike] = None,
    ) -> dict[str, npt.NDArray[np.float32]]: ...

class Decoder:
    def __init__(self, weights_path: str, *, device: str = "auto", threads: Optional[int] = None) -> None: ...
    @property
    def device(self) -> str: ...
    @property
    def output(self) -> str: ...
    def decode(
        self,
        z: npt.ArrayLike,
        lengths: npt.ArrayLike,
        y: Optional[npt.ArrayLike] = None,
        *,
        threshold: Optional[float] = None,
    ) -> dict[str, npt.NDArray[Any]]: ...

class JointSpace:
    def __init__(self, path: str, *, device: str = "auto", threads: Optional[int] = None) -> None: ...
    @property
    def device(self) -> str: ...
    @property
    def d_model(self) -> int: ...
    @property
    def skeleton(self) -> str: ...
    def encode(
        self, motion: Optional[npt.ArrayLike] = None, kp: Optional[npt.ArrayLike] = None,
        offsets: Optional[npt.ArrayLike] = None,
    ) -> dict[str, npt.NDArray[np.float32]]: ...  # "z_m", "z_p" [N, d] of what is given
    def decode(
        self, lengths: npt.ArrayLike, z_m: Optional[npt.ArrayLike] = None, z_p: Optional[npt.ArrayLike] = None,
        output: str = "motion",
    ) -> npt.NDArray[np.float32]: ...  # [sum of lengths, 51] or [sum, 392]
    def interpolate(
        self, motion: npt.ArrayLike, kp: npt.ArrayLike, known: npt.ArrayLike, offsets: Optional[npt.ArrayLike] = None,
    ) -> dict[str, npt.NDArray[np.float32]]: ...  # "motion" [F, 51], "kp" [F, 392]
    def modify(
        self, motion: npt.ArrayLike, kp: npt.ArrayLike, offsets: Optional[npt.ArrayLike] = None,
        edits: Sequence[tuple[int, str, int, int, int]] = (),
    ) -> dict[str, npt.NDArray[np.float32]]: ...
