"""Partial files of a resumable import (`kpe import --resume`): the partial
a killed import left, then damaged (its record, its extents, its bytes)."""

import os
import shutil
import signal
import subprocess
import time

import h5py
import numpy as np

from fuzz import h5edit, text
from fuzz.kinds import Kind

SOURCES = 1000


def killed_import(kpe, src, corpus):
    """Runs `kpe import SRC -o CORPUS --resume` and SIGKILLs it once its
    partial file records a checkpoint (every 2 s): as tests/host/cli's
    ImportResumesAfterAKill does, the child runs in short slices and is
    stopped while the file is read, and waits stopped once until a
    checkpoint is due."""
    os.environ["HDF5_USE_FILE_LOCKING"] = "FALSE"  # read the file kpe holds open
    child = subprocess.Popen(import_command(kpe, src, corpus), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    partial, waited = corpus + ".partial", False
    try:
        while child.poll() is None:
            time.sleep(0.0005)
            child.send_signal(signal.SIGSTOP)
            done = 0
            try:
                with h5py.File(partial, "r") as f:
                    done = int(f["resume/counts"][0]) if "resume/counts" in f else 0
            except Exception:  # noqa: BLE001: h5py raises several kinds on a file being written
                pass  # not there yet, or stopped inside a checkpoint
            if done > 0:
                child.kill()
                child.wait()
                return partial
            if not waited and os.path.exists(partial):
                time.sleep(2.1)
                waited = True
            child.send_signal(signal.SIGCONT)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    return None


def import_command(kpe, src, corpus):
    # The sources are random normals, not bodies: --no-sanity imports them.
    return [kpe, "import", src, "-o", corpus, "--resume", "--threads", "1", "-q", "--no-sanity"]


class Partial(Kind):
    name = "partial"
    ext = ".h5.partial"
    expected_files = ("c.h5.partial",)

    def seeds(self, kpe, folder):
        self.src = os.path.join(folder, "partial-src")
        os.makedirs(self.src, exist_ok=True)
        r = np.random.default_rng(1)
        for i in range(SOURCES):
            np.save(os.path.join(self.src, "m%04d.npy" % i), r.standard_normal((3, 17, 3)).astype(np.float32))
        work = os.path.join(folder, "partial-seed")
        partial = None
        for _ in range(3):  # on a busy machine the import may finish first: again
            shutil.rmtree(work, ignore_errors=True)
            os.makedirs(work)
            partial = killed_import(kpe, self.src, os.path.join(work, "c.h5"))
            if partial:
                break
        if not partial:
            return []
        seed = os.path.join(folder, "c.h5.partial")
        shutil.move(partial, seed)
        return [seed]

    def install(self, mutant, out_dir):
        shutil.copyfile(mutant, os.path.join(out_dir, "c.h5.partial"))
        return os.path.join(out_dir, "c.h5")

    def commands(self, kpe, path, out_dir, seed):
        return [import_command(kpe, self.src, path)]

    def check_accepted(self, kpe, run, out_dir, rerun):
        corpus = os.path.join(out_dir, "c.h5")
        if os.path.exists(corpus + ".partial"):
            run.faults.append("leftover")
            run.notes.append("exit 0 with the partial file left")
        try:
            with h5py.File(corpus, "r") as f:
                if "resume" in f:
                    run.faults.append("bad-output")
                    run.notes.append("committed a file holding /resume")
        except OSError as e:
            run.faults.append("bad-output")
            run.notes.append("exit 0 without a readable corpus: %s" % e)

    # ---- structure ----

    def gen_extent(self, rng, path, seed):
        """A table or /joints resized far beyond its data (the extent a damaged
        partial declares), or cut short."""
        h5edit.copy(seed, path)
        with h5py.File(path, "r+") as f:
            name = rng.choice(("joints", "joints", "offsets", "names"))
            d = f[name]
            size = rng.choice(h5edit.HUGE_EXTENTS + (0, 1, max(0, d.shape[0] - 2)))
            if d.maxshape[0] is None:
                d.resize(size, axis=0)
                return "/%s resized to %d" % (name, size)
        return h5edit.declare_huge(path, name, rng)

    def gen_record(self, rng, path, seed):
        """The resume record's counts, dataset list or fingerprint at and past their limits."""
        h5edit.copy(seed, path)
        with h5py.File(path, "r+") as f:
            how = rng.choice(("counts", "counts", "datasets", "fingerprint", "missing"))
            if how == "counts":
                counts = f["resume/counts"][()].astype(np.int64)
                counts[rng.randrange(len(counts))] = rng.choice(h5edit.ABSURD_INTEGERS)
                h5edit.replace(f, "resume/counts", counts)
                return "counts %s" % counts.tolist()
            if how == "datasets":
                names = list(f["resume/datasets"][()])
                names.append(rng.choice((text.hostile_string(rng), b"joints", b"resume/counts", b"../x", b"")))
                h5edit.replace(f, "resume/datasets", h5edit.string_array(names))
                return "datasets %r" % names[-3:]
            if how == "fingerprint":
                lines = list(f["resume/fingerprint"][()])
                lines[rng.randrange(len(lines))] = text.hostile_string(rng)
                h5edit.replace(f, "resume/fingerprint", h5edit.string_array(lines))
                return "a fingerprint line hostile"
            item = rng.choice(("resume/counts", "resume/datasets", "resume/fingerprint", "offsets", "names"))
            del f[item]
            return "no /%s" % item

    def gen_huge_record(self, rng, path, seed):
        name = rng.choice(("resume/counts", "resume/datasets", "resume/fingerprint"))
        return self.edited_copy(seed, path, h5edit.declare_huge, name, rng)

    def gen_cut(self, rng, path, seed):
        """The file cut where a kill inside a checkpoint could leave it: in its last quarter."""
        with open(seed, "rb") as f:
            data = f.read()
        at = rng.randrange(len(data) * 3 // 4, len(data))
        with open(path, "wb") as f:
            f.write(data[:at])
        return "cut at %d of %d bytes" % (at, len(data))
