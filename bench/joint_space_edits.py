"""The edits of the modification measurement (bench/joint_space_measurements.py):
one phrase, one sign (+1 or -1), a span of 30 fps frames, per test clip, drawn
reproducibly from a seed, with a phrase the clip does not already show there
(its extracted KP holds that class for fewer than MIN_RUN consecutive frames of
the span), and their score by the KPG rule: the output's KP (extracted from the
output motion) holds the edited class for at least MIN_RUN consecutive frames
inside the span."""
import numpy as np

import kpe
from joint_space_motion import longest_run

MIN_RUN = 5          # frames: the KPG rule (kpe describe's and kpg eval's min_run at 30 fps)
SPAN_FRAMES = (20, 60)  # 30 fps frames of a span, inclusive; the issue asks for at least 10
TRIES = 50           # phrase draws per clip before it is passed over


class Edit:
    def __init__(self, clip, name, column, phrase, value, first, last):
        self.clip, self.name, self.column, self.phrase = clip, name, column, phrase
        self.value, self.first, self.last = value, first, last

    def argument(self):
        """`kpe modify --edit` text: SEQUENCE PHRASE SIGN FIRST LAST."""
        return f"{self.name} {self.phrase} {self.value:+d} {self.first} {self.last}"

    def span(self, frames):
        inside = np.zeros(frames, bool)
        inside[self.first:self.last + 1] = True
        return inside

    def as_tuple(self):
        return (self.column, self.value, self.first, self.last)


def choose(clips, count, seed):
    """`count` edits on distinct clips (visited in a seeded order; a clip
    shorter than a span or showing every drawn phrase is passed over)."""
    rng = np.random.default_rng(seed)
    catalog = kpe.catalog()
    columns = np.flatnonzero(clips.available)
    edits = []
    for n in rng.permutation(len(clips)):
        frames = len(clips.clip(n))
        if frames < SPAN_FRAMES[0] + 2 or len(edits) == count:
            continue
        length = int(rng.integers(SPAN_FRAMES[0], min(SPAN_FRAMES[1], frames - 2) + 1))
        first = int(rng.integers(1, frames - length))  # a known frame on each side
        last = first + length - 1
        kp = clips.clip_kp(n)[first:last + 1]
        for _ in range(TRIES):
            column = int(rng.choice(columns))
            value = int(rng.choice([-1, 1]))
            if longest_run(kp[:, column], value) < MIN_RUN:
                edits.append(Edit(int(n), clips.names[n], column, catalog[column]["id"], value, first, last))
                break
    if len(edits) < count:
        raise ValueError(f"only {len(edits)} clips take an edit; {count} were asked for")
    return sorted(edits, key=lambda e: e.clip)


def score(edits, outputs, clips):
    """(share of edits whose output holds the edited class for MIN_RUN
    frames in the span, MPJPE mm of the frames outside the spans, the
    frames' count) over `outputs` (joints [T, 17, 3] per clip, 30 fps)."""
    import joint_space_motion as motion
    held, error, count = 0, 0.0, 0
    joints = np.concatenate([outputs[e.clip] for e in edits])
    offsets = np.concatenate(([0], np.cumsum([len(outputs[e.clip]) for e in edits]))).astype(np.int64)
    kp = motion.kp_of(joints, offsets, clips.skeleton)
    for i, e in enumerate(edits):
        inside = e.span(offsets[i + 1] - offsets[i])
        held += longest_run(kp[offsets[i]:offsets[i + 1]][inside, e.column], e.value) >= MIN_RUN
        s, c = motion.mpjpe_sums(outputs[e.clip], clips.clip(e.clip), ~inside, clips.present)
        error, count = error + s, count + c
    return held / len(edits), 1000.0 * error / max(count, 1), count
