"""Kinematic Prompt Generation: the prompts, their parser and the evaluation
of generated motions, with the rules and report of `kpe kpg eval`."""
import json as _json

from kpe._kpe.kpg import _evaluate, parse, prompts  # noqa: F401

__all__ = ["evaluate", "parse", "prompts"]


def evaluate(motions, prompts, *, offsets=None, names=None, skeleton="kp17", fps=30.0, up_axis="z", units="m",
             profile="paper", threshold=None, device="cpu", min_run=5, threads=None, criterion="sign",
             min_amplitude=None):
    """Score generated motions against their KPG prompts, one prompt per motion.

    motions: as kpe.extract takes joints (one array with offsets, or a list
    of [T, J, 3] arrays), with the same skeleton, fps (one number or one per
    motion), up_axis, units,
    profile, threshold, device and threads; prompts: one KPG prompt line per
    motion; names: one per motion (default "0", "1", ...), "rep{r}/..." names
    giving replications; min_run: frames a sign must last (the paper's 5);
    criterion: "sign" (the paper's rule), "amplitude" or "adaptive", as
    `kpe kpg eval --criterion`; min_amplitude: {type: value} as
    --min-amplitude TYPE=VALUE (metres, radians for lap).

    Returns the JSON report of `kpe kpg eval -o` as a dict: accuracy,
    evaluated, not_evaluated, per_type, per_category, replications (when
    the names carry them), activity, min_run, device, accuracy_amplitude,
    criterion and samples (name, prompt, category, hit, hit_amplitude,
    frames, amplitude).
    """
    amplitudes = [f"{k}={v!r}" for k, v in (min_amplitude or {}).items()]
    return _json.loads(_evaluate(motions, list(prompts), offsets, names, skeleton, fps, up_axis, units, profile,
                                 threshold, device, min_run, threads, criterion, amplitudes))
