"""Partial files of a resumable import (`kpe import --resume`): the partial
a killed import left, then damaged (its record, its extents, its bytes)."""

import os
import shutil
import signal
import subprocess
import time

import h5py
import numpy as np

from fuzz import h5edit
from fuzz.kinds import Kind

SOURCES = 1000


# The resume record lives in the partial file's 4 KiB HDF5 user block, two
# slots written in turn (host/hdf5/resume_record_slots.h): all zero until
# the first checkpoint.
USER_BLOCK = 4096
SLOT = USER_BLOCK // 2


def has_checkpoint(partial):
    try:
        with open(partial, "rb") as f:
            return any(f.read(USER_BLOCK))
    except OSError:
        return False


def killed_import(kpe, src, corpus):
    """Runs `kpe import SRC -o CORPUS --resume --checkpoint-files 50` and
    SIGKILLs it once its partial file holds a checkpoint's record: as
    tests/host/cli's ImportResumesAfterAKill does, the child runs in short
    slices and is stopped while the file is read."""
    child = subprocess.Popen(import_command(kpe, src, corpus) + ["--checkpoint-files", "50"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    partial = corpus + ".partial"
    try:
        while child.poll() is None:
            time.sleep(0.0005)
            child.send_signal(signal.SIGSTOP)
            if has_checkpoint(partial):
                child.kill()
                child.wait()
                return partial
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
        """The resume record's slots damaged: zeroed, torn, swapped, one copied
        over the other, bytes flipped, or set to all ones."""
        with open(seed, "rb") as f:
            data = bytearray(f.read())
        slots = [data[:SLOT], data[SLOT:USER_BLOCK]]
        how = rng.choice(("zero", "torn", "swap", "copy", "flip", "ones"))
        k = rng.randrange(2)
        if how == "zero":
            slots[k] = bytearray(SLOT)
        elif how == "torn":
            cut = rng.randrange(1, 64)
            slots[k] = slots[k][:cut] + bytearray(SLOT - cut)
        elif how == "swap":
            slots.reverse()
        elif how == "copy":
            slots[1 - k] = bytearray(slots[k])
        elif how == "flip":
            for _ in range(rng.randint(1, 8)):
                slots[k][rng.randrange(64)] ^= 1 << rng.randrange(8)
        else:
            slots[k] = bytearray(b"\xff" * SLOT)
        data[:USER_BLOCK] = slots[0] + slots[1]
        with open(path, "wb") as f:
            f.write(data)
        return "record slot %d %s" % (k, how)

    def gen_huge_record(self, rng, path, seed):
        """The fingerprint the record points at, declaring a huge extent."""
        return self.edited_copy(seed, path, h5edit.declare_huge, "resume/fingerprint", rng)

    def gen_cut(self, rng, path, seed):
        """The file cut where a kill inside a checkpoint could leave it: in its last quarter."""
        with open(seed, "rb") as f:
            data = f.read()
        at = rng.randrange(len(data) * 3 // 4, len(data))
        with open(path, "wb") as f:
            f.write(data[:at])
        return "cut at %d of %d bytes" % (at, len(data))
