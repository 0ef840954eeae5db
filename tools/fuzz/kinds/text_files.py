"""Text inputs: caption files (`kpe import --texts`) and prompt files
(`kpe kpg eval --prompts`): hostile text, huge lines, millions of lines,
FIFOs that never deliver."""

import os
import subprocess

import h5py
import numpy as np

from fuzz import h5edit, text
from fuzz.kinds import Invalid, Kind, corpus_must_extract
from fuzz.kinds.corpus import make_corpus


def gen_fifo(path):
    """A FIFO nobody writes: a reader that opens it unchecked blocks forever
    (as on /proc/kmsg)."""
    os.mkfifo(path)
    return "a FIFO"


class Captions(Kind):
    name = "captions"
    ext = ".txt"

    def seeds(self, kpe, folder):
        self.src = os.path.join(folder, "caption-src")
        os.makedirs(self.src, exist_ok=True)
        r = np.random.default_rng(1)
        self.names = [b"m%d" % i for i in range(3)]
        for name in self.names:
            np.save(os.path.join(self.src, name.decode() + ".npy"), r.standard_normal((12, 22, 3)).astype(np.float32))
        path = os.path.join(folder, "captions.txt")
        with open(path, "wb") as f:
            f.write(b"\n".join(self.lines()) + b"\n")
        return [path]

    def lines(self):
        return [name + b"\ta person walks forward" for name in self.names]

    def commands(self, kpe, path, out_dir, seed):
        return [[kpe, "import", self.src, "-o", os.path.join(out_dir, "out.h5"), "--texts", path, "--format", "npy",
                 "--strict", "-q"]]

    def check_accepted(self, kpe, run, out_dir, rerun):
        corpus_must_extract(kpe, run, out_dir, rerun)

    # ---- structure ----

    def gen_hostile(self, rng, path, seed):
        data, how = text.hostile_text_file(self.lines(), rng)
        self.write(path, data)
        return Invalid(how) if how == "nul" else how  # a NUL would cut the caption silently

    def gen_big_caption(self, rng, path, seed):
        size = rng.choice((1 << 20, 8 << 20))
        lines = self.lines()
        lines[0] += b" " + b"x" * size
        self.write(path, b"\n".join(lines) + b"\n")
        return "a caption of %d bytes" % size

    def gen_many_lines(self, rng, path, seed):
        count = rng.choice((100000, 1000000))
        how = rng.choice(("same name", "other names", "tabs only"))
        line = {"same name": b"m0\tx", "other names": b"", "tabs only": b"\t"}[how]
        if how == "other names":
            body = b"".join(b"n%d\tx\n" % i for i in range(count))
        else:
            body = (line + b"\n") * count
        self.write(path, b"\n".join(self.lines()) + b"\n" + body)
        return "%d lines (%s)" % (count, how)

    def gen_names(self, rng, path, seed):
        lines = self.lines()
        how = rng.choice(("duplicate", "hostile", "no-tab", "many-tabs"))
        if how == "duplicate":
            lines.append(b"m0\ta person jumps")
        elif how == "hostile":
            lines.append(text.hostile_string(rng) + b"\tcaption")
        elif how == "no-tab":
            lines[0] = lines[0].replace(b"\t", b" ")
        else:
            lines[0] = lines[0].replace(b"\t", b"\t" * 1000)
        self.write(path, b"\n".join(lines) + b"\n")
        return how

    def gen_fifo(self, rng, path, seed):
        return gen_fifo(path)


class Prompts(Kind):
    name = "prompts"
    ext = ".txt"

    def seeds(self, kpe, folder):
        prompts = subprocess.run([kpe, "kpg", "prompts"], check=True, stdout=subprocess.PIPE).stdout
        self.base = prompts.split(b"\n")[:3]
        # Generated motions named by line number, and 200 replications of line 0
        # (what a prompt file of millions of lines costs per replication).
        self.motions = []
        for name, names in (("lines", ["0", "1", "2"]), ("reps", ["rep%d/0" % r for r in range(200)])):
            path = os.path.join(folder, "motions-%s.h5" % name)
            make_corpus(kpe, path, sequences=len(names))
            with h5py.File(path, "r+") as f:
                h5edit.replace(f, "names", h5edit.string_array(names))
            self.motions.append(path)
        path = os.path.join(folder, "prompts.txt")
        with open(path, "wb") as f:
            f.write(b"\n".join(self.base) + b"\n")
        return [path]

    def commands(self, kpe, path, out_dir, seed):
        return [[kpe, "kpg", "eval", "--motions", motions, "--prompts", path, "-o", os.path.join(out_dir, "r.json"),
                 "--device", "cpu", "--threads", "1", "-q"] for motions in self.motions]

    # ---- structure ----

    def gen_hostile(self, rng, path, seed):
        data, how = text.hostile_text_file(self.base, rng)
        self.write(path, data)
        return how

    def gen_many_lines(self, rng, path, seed):
        count = rng.choice((100000, 1000000, 5000000))
        self.write(path, b"\n".join(self.base) + b"\n" + b"\n" * count)
        return "%d empty lines" % count

    def gen_long_prompt(self, rng, path, seed):
        size = rng.choice((1 << 16, 1 << 20, 8 << 20))
        how = rng.choice(("words", "then"))
        piece = b" x" if how == "words" else b" then " + self.base[0]
        self.write(path, self.base[0] + piece * (size // len(piece)) + b"\n" + b"\n".join(self.base[1:]) + b"\n")
        return "a prompt of %d bytes (%s)" % (size, how)

    def gen_fifo(self, rng, path, seed):
        return gen_fifo(path)
