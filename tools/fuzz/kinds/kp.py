"""KP files (`kpe info`, `kpe describe` as JSON, text and SVG)."""

import os
import xml.etree.ElementTree as ElementTree

import h5py

from fuzz import h5edit, text
from fuzz.kinds import Invalid, Kind, absurd_root_fps, quiet
from fuzz.kinds.corpus import make_corpus


class KpFile(Kind):
    name = "kp"
    ext = ".h5"

    def seeds(self, kpe, folder):
        seeds, corpus = [], make_corpus(kpe, os.path.join(folder, "corpus.h5"))
        for compression in ("scaleoffset", "none"):
            seeds.append(os.path.join(folder, "kp-%s.h5" % compression))
            quiet([kpe, "extract", corpus, "-o", seeds[-1], "--device", "cpu", "-q", "--compression", compression,
                   "--force"])
        with h5py.File(seeds[0], "r") as f:
            self.first_name = f["names"][0].decode()
        return seeds

    def commands(self, kpe, path, out_dir, seed):
        return [[kpe, "info", path], [kpe, "describe", path, "--json"], [kpe, "describe", path],
                [kpe, "describe", path, "--name", self.first_name, "--svg", os.path.join(out_dir, "t.svg")]]

    def check_accepted(self, kpe, run, out_dir, rerun):
        svg = os.path.join(out_dir, "t.svg")
        if "--svg" in run.cmd and os.path.exists(svg):
            try:
                ElementTree.parse(svg)
            except ElementTree.ParseError as e:
                run.faults.append("bad-output")
                run.notes.append("the SVG is not well-formed XML: %s" % e)

    # ---- structure ----

    def gen_fps(self, rng, path, seed):
        # `info` shows a KP file whatever it holds; `describe` must refuse it.
        return self.edited_copy(seed, path, absurd_root_fps, rng, ("describe",))

    def gen_kp_values(self, rng, path, seed):
        """/kp values outside -1..1 (read as signs today)."""
        h5edit.copy(seed, path)
        with h5py.File(path, "r+") as f:
            kp = f["kp"][()]
            value = rng.choice((2, -2, 127, -128, 5))
            # In the first sequence, which `describe --name` reads too.
            first = int(f["offsets"][1])
            for _ in range(rng.randint(1, 20)):
                kp[rng.randrange(first), rng.randrange(kp.shape[1])] = value
            f["kp"][...] = kp
        return Invalid("kp value %d" % value, ("describe",))

    def gen_names(self, rng, path, seed):
        return self.edited_copy(seed, path, h5edit.damage_names, rng)

    def gen_huge_extent(self, rng, path, seed):
        name = rng.choice(("kp", "offsets", "names", "phrases", "available"))
        return self.edited_copy(seed, path, h5edit.declare_huge, name, rng)

    def gen_offsets(self, rng, path, seed):
        return self.edited_copy(seed, path, h5edit.absurd_offsets, rng)

    def gen_attributes(self, rng, path, seed):
        h5edit.copy(seed, path)
        item = rng.choice(("threshold", "profile", "skeleton", "engine_version", "source"))
        value = rng.choice(h5edit.ABSURD_NUMBERS) if item == "threshold" else text.hostile_string(rng)
        h5edit.set_attribute(path, "/", item, value)
        return "%s %r" % (item, value)
