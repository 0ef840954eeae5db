#!/usr/bin/python3
"""Fuzz kpe's input readers with damaged files: byte flips and truncations.

For each input kind it builds small seed files (or takes --seeds), mutates
them, runs the kpe binary on each mutant under a wall-clock timeout and an
address-space limit, and reports:

  crash      kpe was killed by a signal (segfault, abort, ...)
  hang       kpe ran past --timeout and was killed
  leftover   kpe failed, yet files remain in its (fresh, empty) output folder
  multiline  kpe failed with more than one line on stderr
  contained  kpe refused the file as a "damaged HDF5 file" because a
             contained child (the metadata probe, or one reading strings)
             crashed, hung or ran out of memory, or because its shape claims
             more than it stores (not a fault: what would have crashed or
             hung kpe itself; kept too)
  exit 0     kpe accepted the mutant (not a fault: a flip in raw data is
             still a valid file)

Every faulty mutant is kept under WORKDIR/findings/ with the command that
failed, to reproduce it. Not part of CI: a developer runs it for minutes:

  /usr/bin/python3 tools/fuzz_inputs.py --kpe build/kpe --kind corpus --minutes 3

Seeds are written with numpy (the Debian /usr/bin/python3 has it); corpora
and KP files with kpe itself (`kpe sample`, `kpe extract`).
"""

import argparse
import os
import random
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import zipfile
import pickle

KINDS = ("corpus", "kp", "bvh", "npy", "npz", "pickle")
SAMPLES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "motion-samples")


def run(cmd, timeout, memory_bytes, cwd):
    """Runs cmd; returns (returncode or None on timeout, stderr text)."""
    def limits():
        os.setsid()
        resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    env = dict(os.environ, LP_NUM_THREADS="1")
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            preexec_fn=limits, env=env)
    try:
        _, err = proc.communicate(timeout=timeout)
        return proc.returncode, err.decode("utf-8", "replace")
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return None, ""


# ---- Seeds -------------------------------------------------------------------

def make_seeds(kind, kpe, folder):
    """Small seed files of `kind` in `folder`."""
    import numpy as np  # the Debian python3 has it
    rng = np.random.default_rng(1)
    seeds = []
    if kind in ("corpus", "kp"):
        corpus = os.path.join(folder, "corpus.h5")
        subprocess.run([kpe, "sample", "-o", corpus, "--sequences", "3", "--min-frames", "8",
                        "--max-frames", "20"], check=True, stdout=subprocess.DEVNULL)
        seeds.append(corpus)
        if kind == "corpus":
            # gzip /joints as h5py writes them (its own chunks: one joint
            # coordinate each; whole-frame chunks with the shuffle filter):
            # kpe parses these chunks itself (DeflateChunkReader).
            import h5py
            for name, options in (("gzip", {}), ("shuffle", {"chunks": (8, 17, 3), "shuffle": True})):
                seeds.append(os.path.join(folder, "corpus-%s.h5" % name))
                with h5py.File(corpus, "r") as a, h5py.File(seeds[-1], "w") as b:
                    for key, value in a.attrs.items():
                        b.attrs[key] = value
                    for item in a:
                        if item == "joints":
                            b.create_dataset(item, data=a[item][()], compression="gzip", **options)
                        else:
                            a.copy(item, b)
        if kind == "kp":
            seeds = []
            for compression in ("scaleoffset", "none"):
                kp = os.path.join(folder, "kp-%s.h5" % compression)
                subprocess.run([kpe, "extract", corpus, "-o", kp, "--device", "cpu", "-q",
                                "--compression", compression], check=True, stdout=subprocess.DEVNULL)
                seeds.append(kp)
    elif kind == "bvh":
        bvh = os.path.join(SAMPLES, "bvh", "cmu", "131_03.bvh")
        if os.path.exists(bvh):
            # The hierarchy and a few frames: damage in either part matters.
            with open(bvh, "rb") as f:
                lines = f.read().split(b"\n")
            motion = lines.index(b"MOTION") if b"MOTION" in lines else lines.index(b"MOTION\r")
            frames = lines[motion + 3:motion + 13]
            text = lines[:motion + 1] + [b"Frames: %d" % len(frames)] + [lines[motion + 2]] + frames
            seeds.append(os.path.join(folder, "clip.bvh"))
            with open(seeds[-1], "wb") as f:
                f.write(b"\n".join(text) + b"\n")
    elif kind == "npy":
        joints = rng.standard_normal((12, 22, 3)).astype(np.float32)
        seeds.append(os.path.join(folder, "motion.npy"))
        np.save(seeds[-1], joints)
    elif kind == "npz":
        seeds.append(os.path.join(folder, "motion.npz"))
        np.savez(seeds[-1], joints=rng.standard_normal((12, 22, 3)).astype(np.float32),
                 fps=np.array(30.0))
        seeds.append(os.path.join(folder, "compressed.npz"))
        np.savez_compressed(seeds[-1], joints=rng.standard_normal((12, 22, 3)).astype(np.float32))
    elif kind == "pickle":
        # MDM's results.npy: a pickled dict in a .npy (allow_pickle).
        results = {"motion": rng.standard_normal((2, 22, 3, 16)).astype(np.float32),
                   "text": ["a person walks", "a person jumps"], "lengths": np.array([16, 12]),
                   "num_samples": 2, "num_repetitions": 1}
        seeds.append(os.path.join(folder, "results.npy"))
        np.save(seeds[-1], np.array(results, dtype=object), allow_pickle=True)
    return seeds


def commands(kind, kpe, path, out_dir):
    """The kpe runs a mutant of `kind` goes through, each writing (if at all) in out_dir."""
    out = os.path.join(out_dir, "out.h5")
    if kind == "corpus":
        return [[kpe, "info", path], [kpe, "extract", path, "-o", out, "--device", "cpu", "-q"]]
    if kind == "kp":
        return [[kpe, "info", path], [kpe, "describe", path, "--json"]]
    fmt = {"bvh": "bvh", "npy": "npy", "npz": "npy", "pickle": "mdm"}[kind]
    return [[kpe, "import", path, "-o", out, "--format", fmt, "--strict", "-q"]]


# ---- Mutations ---------------------------------------------------------------

def mutate(data, rng):
    """Byte flips (half of them near the ends, where HDF5 and zip keep their
    metadata), a truncation, or both."""
    data = bytearray(data)
    how = rng.choice(("flip", "flip", "truncate", "both"))
    if how in ("flip", "both"):
        for _ in range(rng.randint(1, 8)):
            if rng.random() < 0.5:
                pos = rng.randrange(len(data))
            else:
                edge = min(len(data), 4096)
                pos = rng.randrange(edge) if rng.random() < 0.5 else len(data) - 1 - rng.randrange(edge)
            if rng.random() < 0.5:
                data[pos] ^= 1 << rng.randrange(8)
            else:
                data[pos] = rng.randrange(256)
    if how in ("truncate", "both"):
        del data[rng.randrange(1, len(data)):]
    return bytes(data), how


# ---- The loop ----------------------------------------------------------------

def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--kpe", required=True, help="the kpe binary")
    p.add_argument("--kind", required=True, choices=KINDS)
    p.add_argument("--seeds", nargs="*", help="seed files (default: small ones made here)")
    p.add_argument("--minutes", type=float, default=3.0)
    p.add_argument("--runs", type=int, default=0, help="stop after this many mutants (default: by time)")
    p.add_argument("--timeout", type=float, default=20.0, help="seconds per kpe run before it counts as a hang")
    p.add_argument("--memory-mb", type=int, default=4096, help="address-space limit per kpe run")
    p.add_argument("--seed", type=int, default=1, help="random seed")
    p.add_argument("--workdir", help="where mutants and findings go (default: a new temp folder)")
    a = p.parse_args()

    kpe = os.path.abspath(a.kpe)
    work = a.workdir or tempfile.mkdtemp(prefix="kpe-fuzz-%s-" % a.kind)
    os.makedirs(work, exist_ok=True)
    findings = os.path.join(work, "findings")
    os.makedirs(findings, exist_ok=True)
    seeds = a.seeds or make_seeds(a.kind, kpe, work)
    if not seeds:
        sys.exit("fuzz_inputs: no seeds for %s (give --seeds)" % a.kind)
    seed_bytes = [(s, open(s, "rb").read()) for s in seeds]
    ext = os.path.splitext(seeds[0])[1]

    rng = random.Random(a.seed)
    counts = dict(runs=0, kpe_runs=0, crash=0, hang=0, leftover=0, multiline=0, contained=0, accepted=0)
    deadline = time.monotonic() + a.minutes * 60
    mutant = os.path.join(work, "mutant" + ext)
    out_dir = os.path.join(work, "out")
    while time.monotonic() < deadline and (a.runs == 0 or counts["runs"] < a.runs):
        seed_path, data = rng.choice(seed_bytes)
        damaged, how = mutate(data, rng)
        with open(mutant, "wb") as f:
            f.write(damaged)
        counts["runs"] += 1
        for cmd in commands(a.kind, kpe, mutant, out_dir):
            shutil.rmtree(out_dir, ignore_errors=True)
            os.makedirs(out_dir)
            code, err = run(cmd, a.timeout, a.memory_mb << 20, out_dir)
            counts["kpe_runs"] += 1
            faults = []
            if code is None:
                faults.append("hang")
            elif code < 0:
                faults.append("crash")
            elif code == 0:
                counts["accepted"] += 1
            else:
                if os.listdir(out_dir):
                    faults.append("leftover")
                # '\n' only: splitlines() also splits at the control bytes a
                # flip puts into a quoted token.
                if len([line for line in err.split("\n") if line.strip()]) > 1:
                    faults.append("multiline")
                if "damaged HDF5 file" in err:
                    faults.append("contained")
            for fault in faults:
                counts[fault] += 1
                name = "%s-%05d-%s%s" % (fault, counts["runs"], cmd[1], ext)
                shutil.copy(mutant, os.path.join(findings, name))
                with open(os.path.join(findings, name + ".txt"), "w") as f:
                    f.write("seed %s, %s\n%s\nexit %s\n%s\nleft: %s\n" % (
                        os.path.basename(seed_path), how, " ".join(cmd), code, err,
                        os.listdir(out_dir)))
    print("%s: %d mutants, %d kpe runs: %d crashes, %d hangs, %d leftovers, %d multi-line errors; "
          "%d contained (damaged HDF5 files), %d accepted (exit 0); findings in %s" % (
              a.kind, counts["runs"], counts["kpe_runs"], counts["crash"], counts["hang"],
              counts["leftover"], counts["multiline"], counts["contained"], counts["accepted"], findings))
    sys.exit(1 if counts["crash"] or counts["hang"] or counts["leftover"] or counts["multiline"] else 0)


if __name__ == "__main__":
    main()
