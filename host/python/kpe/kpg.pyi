from typing import Any, Optional, Sequence, Union

import numpy.typing as npt

from kpe import Joints

def prompts(*, seed: int = 0, pairs: Optional[int] = None, wording: str = "release") -> list[str]: ...
def parse(line: str, *, profile: str = "paper") -> dict[str, Any]: ...
def evaluate(
    motions: Joints,
    prompts: Sequence[str],
    *,
    offsets: Optional[npt.ArrayLike] = None,
    names: Optional[Sequence[str]] = None,
    skeleton: str = "kp17",
    fps: Union[float, Sequence[float]] = 30.0,  # one number, or one per motion
    up_axis: str = "z",
    units: str = "m",
    profile: str = "paper",
    threshold: Optional[float] = None,
    device: str = "cpu",
    min_run: int = 5,
    threads: Optional[int] = None,
) -> dict[str, Any]: ...
