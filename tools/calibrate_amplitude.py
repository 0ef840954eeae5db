#!/usr/bin/env python3
"""Calibrate the amplitude criterion's per-type minimums on labelled real motion.

Usage (docs/kpg.md, "Calibration of the amplitude minimums"):

    kpe extract /work/data/train.h5 -o /tmp/train_kp.h5 --indicators
    PYTHONPATH=build/python /usr/bin/python3 tools/calibrate_amplitude.py \
        --corpus /work/data/train.h5 --kp /tmp/train_kp.h5 [--markdown table.md] [--json out.json]

and, to check the engine against it (exit 1 on any clip where they differ):

    kpe describe /work/data/train.h5 --json [--criterion adaptive] > /tmp/described.json
    PYTHONPATH=build/python /usr/bin/python3 tools/calibrate_amplitude.py \
        --corpus /work/data/train.h5 --kp /tmp/train_kp.h5 --check-describe /tmp/described.json [--criterion adaptive]

The corpus is the joint-space training split (Bandai-Namco dataset-1 and the dataset-2
files whose trailing number is not a multiple of 10; CMU clips and anything of the test
split are skipped). Each clip's name carries its content ("dataset-2_raise-up-left-hand_
active_001"); CONTENTS below says which phrases that content implies (they must hold)
and which it rules out (the mirrored hand or direction, or travel for a motion on the
spot). A phrase holds in a clip when it has a run of at least --min-run frames that
counts under the criterion.

The run amplitudes are computed here in numpy, independently of the engine
(engine/kpg/run_amplitude.h defines them):
  pp, pdp, lap, gvp  runs are the KP classes' sign runs; amplitude = |sum of the
                     run's indicators| (metres; radians for lap)
  prpp, lop          runs are stretches where sign * indicator >= margin; their
                     amplitude is the smallest |indicator|, so a relation holds at
                     margin M when some min_run consecutive frames all have
                     sign * indicator >= M
Minimums of the metre types are per metre of the clip's standing height, measured
from its KP-form joints (kpe.conform) as engine/kpg/amplitude_criterion.h says: the
median over the first 30 frames of the bone chain head-neck-pelvis-hip-knee-foot (the
mean of both legs). lap's minimum is in radians.

For each clip and phrase the script finds the largest minimum under which the phrase
still holds (its critical value), so that any grid of minimums is read off at once.
For each type it then chooses the default: among the grid values under which every
implied phrase of the type holds in >= 95% of its content's clips and every ruled-out
one in <= 10%, the geometric middle of that feasible range; where no value is
feasible, the value with the fewest failures, reported as such.
"""
import argparse
import json
import math
import re
import sys

import h5py
import numpy as np

TYPES = ["pp", "pdp", "prpp", "lop", "lap", "gvp"]  # PhraseType order (engine/kp/catalog.h)
DIFFERENCED = {"pp", "pdp", "lap", "gvp"}
METRE_TYPES = {"pp", "pdp", "prpp", "lop", "gvp"}  # minimums per metre of height
HEIGHT_FRAMES = 30  # kHeightFrames
ADAPTIVE_SHARE = 0.25  # kAdaptiveShareOfIntensity
ADAPTIVE_FLOOR = 1.0  # kAdaptiveFloorShare
IMPLIED_TARGET = 0.95
RULED_OUT_TARGET = 0.10

# The minimums tried per type (per metre of height; radians for lap): a geometric grid
# of 64 values, and the coarser one the report shows.
GRID_RANGE = {"pp": (0.004, 0.4), "pdp": (0.004, 0.4), "prpp": (0.004, 0.4), "lop": (0.004, 0.4),
              "lap": (0.02, 2.0), "gvp": (0.01, 1.0)}
SHOWN = {"pp": [0.01, 0.03, 0.05, 0.07, 0.1, 0.15], "pdp": [0.01, 0.03, 0.05, 0.1, 0.13, 0.2],
         "prpp": [0.01, 0.03, 0.05, 0.1, 0.15, 0.2], "lop": [0.01, 0.03, 0.05, 0.07, 0.1, 0.15],
         "lap": [0.05, 0.1, 0.2, 0.3, 0.5, 0.7], "gvp": [0.02, 0.05, 0.1, 0.15, 0.2, 0.3]}


def grid(t):
    lo, hi = GRID_RANGE[t]
    return list(np.geomspace(lo, hi, 64))

# A phrase "ID+" or "ID-" (sign of the KP class); "A|B" holds when either holds
# (a content that does not say which hand). Roles: "implied" must hold, "ruled out"
# should not.
STILL = ["gvp:fb+", "gvp:fb-", "gvp:rl+", "gvp:rl-"]  # a motion on the spot travels nowhere
CONTENTS = {
    "raise-up-left-hand": {
        "implied": ["pp:left_wrist:ud+", "pdp:left_wrist:pelvis+", "prpp:left_wrist:right_wrist:ud+",
                    "lop:left_wrist:left_elbow:ud+", "lap:left_upper_arm+|lap:left_arm-"],
        "ruled out": ["pp:right_wrist:ud+", "pdp:right_wrist:pelvis+", "prpp:left_wrist:right_wrist:ud-",
                      "lop:right_wrist:right_elbow:ud+", "lap:right_upper_arm+", "lap:right_arm-"] + STILL,
    },
    "raise-up-right-hand": {
        "implied": ["pp:right_wrist:ud+", "pdp:right_wrist:pelvis+", "prpp:left_wrist:right_wrist:ud-",
                    "lop:right_wrist:right_elbow:ud+", "lap:right_upper_arm+|lap:right_arm-"],
        "ruled out": ["pp:left_wrist:ud+", "pdp:left_wrist:pelvis+", "prpp:left_wrist:right_wrist:ud+",
                      "lop:left_wrist:left_elbow:ud+", "lap:left_upper_arm+", "lap:left_arm-"] + STILL,
    },
    "raise-up-both-hands": {
        "implied": ["pp:left_wrist:ud+", "pp:right_wrist:ud+", "pdp:left_wrist:pelvis+", "pdp:right_wrist:pelvis+",
                    "lop:left_wrist:left_elbow:ud+", "lop:right_wrist:right_elbow:ud+",
                    "lap:left_upper_arm+|lap:left_arm-", "lap:right_upper_arm+|lap:right_arm-"],
        "ruled out": STILL,
    },
    "wave-left-hand": {
        "implied": ["pp:left_wrist:rl+", "pp:left_wrist:rl-", "pdp:left_wrist:pelvis+",
                    "prpp:left_wrist:right_wrist:ud+", "lop:left_wrist:left_elbow:ud+"],
        "ruled out": ["pp:right_wrist:rl+", "pp:right_wrist:rl-", "pdp:right_wrist:pelvis+",
                      "prpp:left_wrist:right_wrist:ud-", "lop:right_wrist:right_elbow:ud+"] + STILL,
    },
    "wave-right-hand": {
        "implied": ["pp:right_wrist:rl+", "pp:right_wrist:rl-", "pdp:right_wrist:pelvis+",
                    "prpp:left_wrist:right_wrist:ud-", "lop:right_wrist:right_elbow:ud+"],
        "ruled out": ["pp:left_wrist:rl+", "pp:left_wrist:rl-", "pdp:left_wrist:pelvis+",
                      "prpp:left_wrist:right_wrist:ud+", "lop:left_wrist:left_elbow:ud+"] + STILL,
    },
    "wave-both-hands": {
        "implied": ["pp:left_wrist:rl+", "pp:left_wrist:rl-", "pp:right_wrist:rl+", "pp:right_wrist:rl-",
                    "pdp:left_wrist:pelvis+", "pdp:right_wrist:pelvis+", "lop:left_wrist:left_elbow:ud+",
                    "lop:right_wrist:right_elbow:ud+"],
        "ruled out": STILL,
    },
    "walk": {
        "implied": ["gvp:fb+", "pp:left_foot:fb+", "pp:right_foot:fb+", "pdp:left_foot:right_foot+",
                    "prpp:left_foot:right_foot:fb+", "prpp:left_foot:right_foot:fb-", "lap:left_leg-", "lap:right_leg-"],
        "ruled out": ["gvp:fb-"],
    },
    "walk-turn-left": {"implied": ["gvp:fb+", "lap:left_leg-", "lap:right_leg-"], "ruled out": ["gvp:fb-"]},
    "walk-turn-right": {"implied": ["gvp:fb+", "lap:left_leg-", "lap:right_leg-"], "ruled out": ["gvp:fb-"]},
    "walk-back": {"implied": ["gvp:fb-", "lap:left_leg-", "lap:right_leg-"], "ruled out": ["gvp:fb+"]},
    "walk-left": {"implied": ["gvp:rl-"], "ruled out": ["gvp:rl+"]},
    "walk-right": {"implied": ["gvp:rl+"], "ruled out": ["gvp:rl-"]},
    "run": {
        "implied": ["gvp:fb+", "pp:left_foot:fb+", "pp:right_foot:fb+", "pdp:left_foot:right_foot+",
                    "prpp:left_foot:right_foot:fb+", "prpp:left_foot:right_foot:fb-", "lap:left_leg-", "lap:right_leg-"],
        "ruled out": ["gvp:fb-"],
    },
    "dash": {
        "implied": ["gvp:fb+", "pp:left_foot:fb+", "pp:right_foot:fb+", "pdp:left_foot:right_foot+",
                    "prpp:left_foot:right_foot:fb+", "prpp:left_foot:right_foot:fb-", "lap:left_leg-", "lap:right_leg-"],
        "ruled out": ["gvp:fb-"],
    },
    "bow": {
        "implied": ["pp:head:fb+", "pp:head:ud-", "pdp:head:left_foot-", "prpp:head:pelvis:fb+",
                    "lop:neck:pelvis:fb+", "lap:left_thigh-", "lap:right_thigh-"],
        "ruled out": ["prpp:head:pelvis:fb-", "lop:neck:pelvis:fb-"] + STILL,
    },
    "bye": {"implied": ["pp:left_wrist:ud+|pp:right_wrist:ud+"], "ruled out": STILL},
    "byebye": {"implied": ["pp:left_wrist:rl+|pp:right_wrist:rl+", "pp:left_wrist:rl-|pp:right_wrist:rl-"],
               "ruled out": STILL},
    "kick": {"implied": ["pp:left_foot:fb+|pp:right_foot:fb+", "pp:left_knee:ud+|pp:right_knee:ud+"], "ruled out": []},
    "punch": {"implied": ["pp:left_wrist:fb+|pp:right_wrist:fb+", "lap:left_arm+|lap:right_arm+"], "ruled out": []},
}


def parse_phrase(text):
    """'pp:left_wrist:ud+' -> ('pp:left_wrist:ud', +1)."""
    if text[-1] not in "+-":
        raise ValueError(f"phrase {text!r}: no sign")
    return text[:-1], 1 if text[-1] == "+" else -1


def content_of(name):
    """The content label of a training clip, or None for one that is not calibrated on.

    'dataset-2/dataset-2_raise-up-left-hand_active_001' -> 'raise-up-left-hand'. CMU
    clips have no label; a dataset-2 clip whose number is a multiple of 10 is of the
    test split and is refused here whatever file it comes from.
    """
    m = re.fullmatch(r"dataset-([12])/dataset-[12]_([a-z-]+)_([a-z-]+)_(\d+)", name)
    if not m:
        return None
    if m.group(1) == "2" and int(m.group(4)) % 10 == 0:
        return None
    return m.group(2)


def sign_runs(kp):
    """Maximal runs of one nonzero class: (starts, ends exclusive, signs)."""
    kp = np.asarray(kp, dtype=np.int8)
    change = np.flatnonzero(np.diff(kp)) + 1
    starts = np.concatenate(([0], change))
    ends = np.concatenate((change, [len(kp)]))
    signs = kp[starts]
    keep = signs != 0
    return starts[keep], ends[keep], signs[keep]


def differenced_runs(kp, indicator):
    """The runs of a differenced column with their amplitudes |sum of indicators|."""
    starts, ends, signs = sign_runs(kp)
    cumulative = np.concatenate(([0.0], np.cumsum(np.asarray(indicator, dtype=np.float64))))
    amplitudes = np.abs(cumulative[ends] - cumulative[starts])
    return starts, ends, signs, amplitudes


def differenced_critical(kp, indicator, sign, min_run):
    """Largest amplitude of a run of `sign` at least min_run frames long (0 if none)."""
    starts, ends, signs, amplitudes = differenced_runs(kp, indicator)
    ok = (signs == sign) & (ends - starts >= min_run)
    return float(amplitudes[ok].max()) if ok.any() else 0.0


def relation_critical(indicator, sign, min_run):
    """Largest margin M with min_run consecutive frames of sign * indicator >= M (0 if none)."""
    x = sign * np.asarray(indicator, dtype=np.float64)
    if len(x) < min_run:
        return 0.0
    windows = np.lib.stride_tricks.sliding_window_view(x, min_run)
    return float(max(windows.min(axis=1).max(), 0.0))


def standing_height(kp_joints):
    """The standing height of a KP-form sequence [T, 17, 3] (engine/kpg/amplitude_criterion.h)."""
    j = np.asarray(kp_joints[:HEIGHT_FRAMES], dtype=np.float64)
    (pelvis, l_hip, r_hip, l_knee, r_knee, l_foot, r_foot, neck, _, _, head) = (j[:, i] for i in range(11))
    d = lambda a, b: np.linalg.norm(a - b, axis=1)
    leg_l = d(pelvis, l_hip) + d(l_hip, l_knee) + d(l_knee, l_foot)
    leg_r = d(pelvis, r_hip) + d(r_hip, r_knee) + d(r_knee, r_foot)
    heights = d(head, neck) + d(neck, pelvis) + 0.5 * (leg_l + leg_r)
    return float(np.sort(heights)[len(heights) // 2])  # the upper median, as nth_element at n / 2


def heights_of(corpus_path, wanted):
    """Standing height per sequence name, from the corpus's joints in KP form (kpe.conform)."""
    import kpe  # the build's module: PYTHONPATH=build/python

    c = kpe.read_corpus(corpus_path)
    names = list(c["names"])
    keep = [i for i, n in enumerate(names) if n in wanted]
    off = np.asarray(c["offsets"])
    rates = np.asarray(c["rates"], dtype=np.float64)
    joints = [c["joints"][off[i]:off[i + 1]] for i in keep]
    conformed = kpe.conform(joints, fps=rates[keep], skeleton=c["skeleton"], up_axis=c["up_axis"], units=c["units"])
    co = conformed["offsets"]
    return {names[i]: standing_height(conformed["joints"][co[k]:co[k + 1]]) for k, i in enumerate(keep)}


class KpFile:
    """A KP file with /indicators, read one sequence at a time."""

    def __init__(self, path):
        self.file = h5py.File(path, "r")
        if "indicators" not in self.file:
            sys.exit(f"{path}: no /indicators (extract with --indicators)")
        self.names = [n.decode() if isinstance(n, bytes) else n for n in self.file["names"][()]]
        self.offsets = self.file["offsets"][()]
        phrases = [p.decode() if isinstance(p, bytes) else p for p in self.file["phrases"][()]]
        self.column = {p: i for i, p in enumerate(phrases)}
        self.types = [p.split(":")[0] for p in phrases]
        self.threshold = float(self.file.attrs["threshold"])
        if float(self.file.attrs["fps"]) != 30.0:
            sys.exit(f"{path}: not at 30 fps")

    def sequence(self, index):
        a, b = self.offsets[index], self.offsets[index + 1]
        return self.file["kp"][a:b], self.file["indicators"][a:b]


def intensities(kp, ind, types, min_run):
    """Per differenced type, the largest amplitude of any run (of any length: min_run unused)."""
    out = {t: 0.0 for t in DIFFERENCED}
    for col, t in enumerate(types):
        if t in DIFFERENCED:
            starts, ends, _, amplitudes = differenced_runs(kp[:, col], ind[:, col])
            if len(amplitudes):
                out[t] = max(out[t], float(amplitudes.max()))
    return out


def measure(kp_file, heights, min_run):
    """Per calibrated clip: content, height, intensities and each named phrase's critical value.

    A critical value c of a phrase says: the phrase holds under the sign rule when c > 0
    (relations: c >= the extraction threshold), and under a minimum m (physical units)
    when c >= m.
    """
    clips = []
    for index, name in enumerate(kp_file.names):
        content = content_of(name)
        if content not in CONTENTS:
            continue
        kp, ind = kp_file.sequence(index)
        spec = CONTENTS[content]
        phrases = {p for role in spec.values() for alt in role for p in alt.split("|")}
        critical = {}
        for phrase in phrases:
            pid, sign = parse_phrase(phrase)
            col = kp_file.column[pid]
            if kp_file.types[col] in DIFFERENCED:
                critical[phrase] = differenced_critical(kp[:, col], ind[:, col], sign, min_run)
            else:
                critical[phrase] = relation_critical(ind[:, col], sign, min_run)
        clips.append({"name": name, "content": content, "height": heights[name],
                      "intensity": intensities(kp, ind, kp_file.types, min_run), "critical": critical})
    return clips


def phrase_type(phrase):
    return phrase.split(":")[0]


def holds(clip, phrase, criterion, per_height, threshold):
    """Whether `phrase` ('A' or 'A|B') holds in `clip` under `criterion` with the minimums `per_height`."""
    for alt in phrase.split("|"):
        t = phrase_type(alt)
        c = clip["critical"][alt]
        if criterion == "sign":
            ok = c >= threshold if t not in DIFFERENCED else c > 0
        else:
            minimum = per_height[t] * (clip["height"] if t in METRE_TYPES else 1.0)
            if criterion == "adaptive" and t in DIFFERENCED:
                minimum = max(ADAPTIVE_SHARE * clip["intensity"][t], ADAPTIVE_FLOOR * minimum)
            ok = c >= minimum
        if ok:
            return True
    return False


def share(clips, phrase, criterion, per_height, threshold):
    return float(np.mean([holds(c, phrase, criterion, per_height, threshold) for c in clips]))


def rows(clips):
    """(content, role, phrase, the content's clips) for every phrase of CONTENTS with clips."""
    by_content = {}
    for c in clips:
        by_content.setdefault(c["content"], []).append(c)
    for content, spec in CONTENTS.items():
        if content in by_content:
            for role in ("implied", "ruled out"):
                for phrase in spec[role]:
                    yield content, role, phrase, by_content[content]


def type_of_row(phrase):
    types = {phrase_type(a) for a in phrase.split("|")}
    return types.pop() if len(types) == 1 else None


def shortfall(role, s):
    return max(0.0, IMPLIED_TARGET - s) if role == "implied" else max(0.0, s - RULED_OUT_TARGET)


def choose(clips, threshold, min_clips):
    """Per type, the default minimum: the grid value under which the fewest phrases miss their
    target (ties: the least total shortfall), the geometric middle of the run of grid values
    that tie with it. Phrases of contents with fewer than min_clips clips are reported only."""
    chosen = {}
    for t in TYPES:
        values = grid(t)
        counted = [(role, phrase, cs) for content, role, phrase, cs in rows(clips)
                   if type_of_row(phrase) == t and len(cs) >= min_clips]
        shares = [[share(cs, phrase, "amplitude", {t: m}, threshold) for m in values] for _, phrase, cs in counted]
        score = []
        for i, _ in enumerate(values):
            misses = [shortfall(role, s[i]) for (role, _, _), s in zip(counted, shares)]
            score.append((sum(1 for x in misses if x > 0), round(sum(misses), 9)))
        best = min(score)
        first = score.index(best)
        last = first
        while last + 1 < len(values) and score[last + 1] == best:
            last += 1
        value = float(f"{math.sqrt(values[first] * values[last]):.2g}")
        chosen[t] = {"value": value, "misses": best[0], "tied_range": [values[first], values[last]]}
    return chosen


def percent(x):
    return f"{100 * x:.0f}"


def report(clips, chosen, threshold, min_clips):
    """The Markdown tables of docs/kpg.md: per content and phrase, the share of clips in which it
    holds under sign, under the chosen defaults (amplitude, adaptive), and over each type's grid."""
    defaults = {t: chosen[t]["value"] for t in TYPES}
    out = ["| type | default | unit | phrases missing their target |", "|---|---|---|---|"]
    for t in TYPES:
        unit = "rad" if t == "lap" else "m per m of height"
        out.append(f"| {t} | {defaults[t]:g} | {unit} | {chosen[t]['misses']} |")
    out += ["", "| content | clips | phrase | should | sign | amplitude | adaptive |", "|---|---|---|---|---|---|---|"]
    for content, role, phrase, cs in rows(clips):
        s = [share(cs, phrase, c, defaults, threshold) for c in ("sign", "amplitude", "adaptive")]
        goal = "hold" if role == "implied" else "not hold"
        miss = lambda x: "**" + percent(x) + "**" if shortfall(role, x) > 0 and len(cs) >= min_clips else percent(x)
        out.append(f"| {content} | {len(cs)} | `{phrase}` | {goal} | {percent(s[0])} | {miss(s[1])} | {miss(s[2])} |")
    for t in TYPES:
        shown = SHOWN[t]
        out += ["", f"{t} (% of clips; minimum {'rad' if t == 'lap' else 'per m of height'}):", "",
                "| content | phrase | should | sign | " + " | ".join(f"{m:g}" for m in shown) + " |",
                "|---|---|---|---|" + "---|" * len(shown)]
        for content, role, phrase, cs in rows(clips):
            if type_of_row(phrase) != t:
                continue
            cells = [percent(share(cs, phrase, "amplitude", {t: m}, threshold)) for m in shown]
            goal = "hold" if role == "implied" else "not hold"
            out.append(f"| {content} | `{phrase}` | {goal} | {percent(share(cs, phrase, 'sign', defaults, threshold))} | "
                       + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def described_runs(path):
    """Per sequence of a `kpe describe --json` output: its height and the (phrase, sign) of its runs.

    Read line by line in the layout kpe writes (an 800 MB file is not parsed whole)."""
    out, name, phrase = {}, None, None
    with open(path) as f:
        for line in f:
            s = line.strip()
            if line.startswith('    "name": '):
                name = json.loads(s[len('"name": '):].rstrip(","))
                out[name] = [None, set()]
            elif line.startswith('    "height": '):
                out[name][0] = float(s.split(": ")[1].rstrip(","))
            elif s.startswith('"phrase": '):
                phrase = json.loads(s[len('"phrase": '):].rstrip(","))
            elif s.startswith('"sign": ') and phrase is not None:
                out[name][1].add((phrase, int(s.split(": ")[1].rstrip(","))))
                phrase = None
    return out


def check_described(clips, path, criterion, defaults, threshold):
    """Whether the engine (kpe describe --json under `criterion` with the committed defaults) finds
    the phrases holding in the clips where this script does, and measures the same heights."""
    described = described_runs(path)
    agree, differ = 0, []
    for _, _, phrase, cs in rows(clips):
        for c in cs:
            mine = holds(c, phrase, criterion, defaults, threshold)
            theirs = any(alt in described[c["name"]][1] for alt in map(parse_phrase, phrase.split("|")))
            if mine == theirs:
                agree += 1
            else:
                differ.append((c["name"], phrase, mine, theirs))
    height = max(abs(described[c["name"]][0] - c["height"]) for c in clips)
    print(f"{path}: {criterion}: {agree} clip-phrase pairs agree, {len(differ)} differ {differ[:5]}; "
          f"heights differ by at most {height:.3g} m", file=sys.stderr)
    return not differ


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--corpus", required=True, help="the training split's motion corpus (kpe import)")
    parser.add_argument("--kp", required=True, help="its KP file, extracted with --indicators")
    parser.add_argument("--min-run", type=int, default=5)
    parser.add_argument("--min-clips", type=int, default=10,
                        help="contents with fewer clips are reported but not calibrated on (default 10)")
    parser.add_argument("--markdown", help="write the report's tables here")
    parser.add_argument("--json", help="write the chosen defaults and every clip's critical values here")
    parser.add_argument("--check-describe", metavar="JSON",
                        help="`kpe describe CORPUS --json [--criterion C]` of the same corpus: check that the engine "
                             "agrees under the engine's defaults, given as --defaults")
    parser.add_argument("--criterion", default="amplitude", choices=["amplitude", "adaptive"],
                        help="the criterion of --check-describe's file (default amplitude)")
    parser.add_argument("--defaults", default="0.08,0.12,0.08,0.064,0.43,0.15",
                        help="--check-describe: the engine's minimums in type order pp,pdp,prpp,lop,lap,gvp "
                             "(engine/kpg/amplitude_defaults.cpp)")
    args = parser.parse_args()

    kp_file = KpFile(args.kp)
    wanted = {n for n in kp_file.names if content_of(n) in CONTENTS}
    heights = heights_of(args.corpus, wanted)
    clips = measure(kp_file, heights, args.min_run)
    if args.check_describe:
        defaults = dict(zip(TYPES, map(float, args.defaults.split(","))))
        sys.exit(0 if check_described(clips, args.check_describe, args.criterion, defaults, kp_file.threshold) else 1)
    chosen = choose(clips, kp_file.threshold, args.min_clips)
    text = report(clips, chosen, kp_file.threshold, args.min_clips)
    sys.stdout.write(text)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(text)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"defaults": {t: chosen[t] for t in TYPES}, "min_run": args.min_run, "clips": clips}, f, indent=1)


if __name__ == "__main__":
    main()
