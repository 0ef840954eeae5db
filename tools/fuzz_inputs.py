#!/usr/bin/python3
"""Fuzz kpe's input readers with damaged and crafted files.

For each input kind it builds small seed files, then makes mutants: byte
flips and truncations of the seeds ("flip"), and crafted files from the
kind's structure generators (size fields at and past their limits, deep
nesting, memo reuse in pickles, huge declared shapes, End Sites by the
hundred thousand, compressed bombs, hostile text, absurd values: see
--list). Each mutant is saved in WORKDIR/findings/ (with the commands it
goes through) BEFORE kpe runs on it, so a run that takes the machine down
still leaves it; it is removed again when every run was clean. kpe runs
under an address-space limit (--memory-mb) and a file-size limit, and
wait4 gives each run's peak RSS and wall time. Faults:

  crash        kpe was killed by a signal (segfault, abort, ...)
  hang         kpe ran past --timeout and was killed
  over-budget  peak RSS over --budget-mb for an input under 10 MB (50 times
               the input above), "out of memory" under the address-space
               limit, an output past the file-size limit, or slower than
               --time-budget
  leftover     kpe failed, yet files remain in its (fresh, empty) output folder
  multiline    kpe failed with more than one line on stderr
  raw-output   control bytes (ESC, BEL, bare CR, ...) on stdout or stderr
  bad-output   kpe accepted the input but wrote what it then refuses (an
               imported corpus `kpe extract` refuses, an ill-formed SVG, a
               committed corpus still holding /resume)
  accepted-invalid  kpe accepted a mutant its generator marks as one to
               refuse (an fps of NaN or 0, a KP value of 2)
  refused-valid  kpe refused a mutant its generator marks as one to accept
               (a BVH with a UTF-8 BOM or CR-only line ends)

Not faults, counted: "contained" (kpe refused the file as a "damaged HDF5
file" because a contained child crashed, hung or ran out of memory: what
would have crashed kpe itself) and "exit 0" (a flip in raw data is still a
valid file). Not part of CI: a developer runs it for minutes per kind:

  /usr/bin/python3 tools/fuzz_inputs.py --kpe build/kpe --kind corpus --minutes 3
  /usr/bin/python3 tools/fuzz_inputs.py --kpe build/kpe --kind all --minutes 2

Seeds are written with numpy and h5py (the Debian /usr/bin/python3 has
them); corpora and KP files with kpe itself.
"""

import argparse
import json
import os
import random
import shutil
import sys
import tempfile
import time
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from fuzz import runner  # noqa: E402
from fuzz.kinds import all_kinds  # noqa: E402
from fuzz.runner import Invalid, Valid  # noqa: E402

COLUMNS = ("mutants", "kpe_runs") + runner.FAULTS + ("contained", "accepted", "generator_errors")


def save_pending(path, text):
    with open(path, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())


def fresh(folder):
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    return folder


def fuzz_kind(kind, kpe, a, limits, rng, work, log):
    """Runs one kind's mutants until its time is up; returns its counts."""
    folder = os.path.join(work, kind.name)
    os.makedirs(folder, exist_ok=True)
    findings = os.path.join(work, "findings")
    os.makedirs(findings, exist_ok=True)
    seeds = kind.seeds(kpe, folder)
    if not seeds:
        print("%s: no seeds (the shared motion samples or decoder fixtures missing?)" % kind.name)
        return None
    structure = [g for g in kind.generators() if g != "flip"]
    chosen = a.generators.split(",") if a.generators else None
    if chosen:
        unknown = [g for g in chosen if g not in kind.generators()]
        if unknown:
            sys.exit("fuzz_inputs: %s has no generator %s (--list)" % (kind.name, ", ".join(unknown)))
    counts = dict.fromkeys(COLUMNS, 0)
    by_generator = {}
    out_dir = os.path.join(folder, "out")
    deadline = time.monotonic() + a.minutes * 60
    while time.monotonic() < deadline and (a.runs == 0 or counts["mutants"] < a.runs):
        n = counts["mutants"] = counts["mutants"] + 1
        # Half byte flips, half structure, unless --generators chooses.
        gen = rng.choice(chosen) if chosen else ("flip" if not structure or rng.random() < 0.5
                                                 else rng.choice(structure))
        seed = rng.choice(seeds)
        stem = "%s-%05d-%s" % (kind.name, n, gen)
        mutant = os.path.join(findings, "pending-" + stem + kind.ext)
        try:
            how = kind.generate(gen, rng, mutant, seed)
        except Exception:  # noqa: BLE001: a generator's own bug must not end the run
            counts["generator_errors"] += 1
            if counts["generator_errors"] <= 3:
                traceback.print_exc()
            for leftover in (mutant, mutant + ".txt"):
                if os.path.lexists(leftover):
                    os.remove(leftover)
            continue
        size = os.path.getsize(mutant)
        cmds = kind.commands(kpe, kind.install(mutant, fresh(out_dir)), out_dir, seed)
        save_pending(mutant + ".txt", "kind %s, seed %s, generator %s: %s (%d bytes)\n%s\n" % (
            kind.name, os.path.basename(seed), gen, how, size, "\n".join(" ".join(c) for c in cmds)))
        faults, report = [], []
        for i in range(len(cmds)):
            cmd = kind.commands(kpe, kind.install(mutant, fresh(out_dir)), out_dir, seed)[i]
            run = runner.run_kpe(cmd, out_dir, limits)
            runner.judge(run, size, out_dir, limits, kind.expected_files)
            counts["kpe_runs"] += 1
            if run.code == 0:
                counts["accepted"] += 1
                if isinstance(how, Invalid) and how.refused_by(cmd):
                    run.faults.append("accepted-invalid")
                kind.check_accepted(kpe, run, out_dir, lambda c: runner.run_kpe(c, out_dir, limits))
            elif isinstance(how, Valid) and run.code is not None and run.code > 0:
                run.faults.append("refused-valid")
            if run.code != 0 and "damaged HDF5 file" in run.err:
                counts["contained"] += 1
            log.write(json.dumps(dict(kind=kind.name, n=n, generator=gen, how=how, bytes=size, cmd=cmd[1:2],
                                      code=run.code, peak_rss_mb=round(run.peak_rss / runner.MB, 1),
                                      wall_s=round(run.wall, 3), faults=run.faults)) + "\n")
            for fault in run.faults:
                counts[fault] += 1
                by_generator.setdefault(gen, {}).setdefault(fault, 0)
                by_generator[gen][fault] += 1
            faults += [f for f in run.faults if f not in faults]
            report.append("%s\nexit %s, peak RSS %.1f MB, %.2f s\n%s\n%s\nleft: %s\n" % (
                " ".join(cmd), run.code, run.peak_rss / runner.MB, run.wall, "; ".join(run.notes), run.err.strip(),
                sorted(os.listdir(out_dir))))
        log.flush()
        if faults:
            name = os.path.join(findings, "%s-%s%s" % ("+".join(faults), stem, kind.ext))
            os.rename(mutant, name)
            os.rename(mutant + ".txt", name + ".txt")
            with open(name + ".txt", "a") as f:
                f.write("\n".join(report))
        else:
            os.remove(mutant)
            os.remove(mutant + ".txt")
    shutil.rmtree(out_dir, ignore_errors=True)
    print("%s: %s" % (kind.name, ", ".join("%d %s" % (counts[c], c) for c in COLUMNS)))
    for gen, faults in sorted(by_generator.items()):
        print("  %s: %s" % (gen, ", ".join("%d %s" % (v, k) for k, v in sorted(faults.items()))))
    sys.stdout.flush()
    return counts


def main():
    kinds = all_kinds()
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--kpe", help="the kpe binary")
    p.add_argument("--kind", choices=sorted(kinds) + ["all"], help="input kind, or all (each for --minutes)")
    p.add_argument("--generators", help="comma-separated generators of the kind only (default: half flips, "
                                        "half the structure generators)")
    p.add_argument("--list", action="store_true", help="list each kind's generators")
    p.add_argument("--minutes", type=float, default=3.0, help="per kind")
    p.add_argument("--runs", type=int, default=0, help="stop after this many mutants per kind (default: by time)")
    p.add_argument("--timeout", type=float, default=40.0, help="seconds per kpe run before it counts as a hang")
    p.add_argument("--time-budget", type=float, default=20.0, help="seconds per kpe run before it is over budget")
    p.add_argument("--budget-mb", type=int, default=512, help="peak RSS budget for an input under 10 MB")
    p.add_argument("--memory-mb", type=int, default=2048, help="address-space limit per kpe run (RLIMIT_AS)")
    p.add_argument("--file-mb", type=int, default=512, help="file-size limit per kpe run (RLIMIT_FSIZE)")
    p.add_argument("--seed", type=int, default=1, help="random seed")
    p.add_argument("--workdir", help="where seeds, mutants and findings go (default: a new temp folder)")
    a = p.parse_args()
    if a.list:
        for name, kind in sorted(kinds.items()):
            print("%s: %s" % (name, ", ".join(kind.generators())))
        return
    if not a.kpe or not a.kind:
        p.error("--kpe and --kind are required")
    kpe = os.path.abspath(a.kpe)
    limits = runner.Limits(address_space=a.memory_mb * runner.MB, file_size=a.file_mb * runner.MB,
                           timeout=a.timeout, time_budget=a.time_budget, memory_budget=a.budget_mb * runner.MB)
    work = a.workdir or tempfile.mkdtemp(prefix="kpe-fuzz-%s-" % a.kind)
    os.makedirs(work, exist_ok=True)
    rng = random.Random(a.seed)
    faulty = False
    with open(os.path.join(work, "runs.jsonl"), "a") as log:
        for name in sorted(kinds) if a.kind == "all" else [a.kind]:
            counts = fuzz_kind(kinds[name], kpe, a, limits, rng, work, log)
            faulty = faulty or bool(counts and any(counts[f] for f in runner.FAULTS))
    print("findings in %s" % os.path.join(work, "findings"))
    sys.exit(1 if faulty else 0)


if __name__ == "__main__":
    main()
