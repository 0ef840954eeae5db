"""Motion corpora (`kpe info`, `kpe extract`)."""

import os

import h5py
import numpy as np

from fuzz import h5edit, text
from fuzz.kinds import Invalid, Kind, absurd_root_fps, quiet


def make_corpus(kpe, path, sequences=3):
    """A small corpus by `kpe sample` (8-20 frames a sequence); its path."""
    quiet([kpe, "sample", "-o", path, "--sequences", str(sequences), "--min-frames", "8", "--max-frames", "20",
           "--force"])
    return path


class Corpus(Kind):
    name = "corpus"
    ext = ".h5"

    def seeds(self, kpe, folder):
        seeds = [make_corpus(kpe, os.path.join(folder, "corpus.h5"))]
        corpus = seeds[0]
        # gzip /joints as h5py writes them (its own chunks: one joint
        # coordinate each; whole-frame chunks with the shuffle filter):
        # kpe parses these chunks itself (DeflateChunkReader).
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
        return seeds

    def commands(self, kpe, path, out_dir, seed):
        return [[kpe, "info", path],
                [kpe, "extract", path, "-o", os.path.join(out_dir, "out.h5"), "--device", "cpu", "-q"]]

    # ---- structure ----

    def gen_fps(self, rng, path, seed):
        # `info` shows a corpus whatever its rate; `extract` must refuse a bad one.
        return self.edited_copy(seed, path, absurd_root_fps, rng, ("extract",))

    def gen_sequence_fps(self, rng, path, seed):
        h5edit.copy(seed, path)
        with h5py.File(path, "r+") as f:
            n = len(f["names"])
            values = [rng.choice(h5edit.ABSURD_NUMBERS) for _ in range(n)]
            h5edit.replace(f, "fps", np.array(values, dtype=np.float64))
        return "/fps %r" % values

    def gen_header_strings(self, rng, path, seed):
        h5edit.copy(seed, path)
        item = rng.choice(("skeleton", "units", "up_axis"))
        value = text.hostile_string(rng)
        h5edit.set_attribute(path, "/", item, value)
        return "%s %r" % (item, value)

    def gen_offsets(self, rng, path, seed):
        return self.edited_copy(seed, path, h5edit.absurd_offsets, rng)

    def gen_huge_extent(self, rng, path, seed):
        return self.edited_copy(seed, path, h5edit.declare_huge, rng.choice(("joints", "offsets", "names")), rng)

    def gen_gzip_bomb(self, rng, path, seed):
        return self.edited_copy(seed, path, h5edit.gzip_bomb, "joints", rng)

    def gen_names(self, rng, path, seed):
        h5edit.copy(seed, path)
        how = h5edit.damage_names(path, rng)
        return Invalid(how, only=("extract",)) if " duplicate" in how else how

    def gen_texts(self, rng, path, seed):
        h5edit.copy(seed, path)
        with h5py.File(path, "r+") as f:
            n = len(f["names"])
            big = rng.choice((1 << 20, 8 << 20))
            how = rng.choice(("hostile", "big"))
            texts = [text.hostile_string(rng) for _ in range(n)] if how == "hostile" else [b"t" * big] * n
            h5edit.replace(f, "texts", h5edit.string_array(texts))
        return "texts: %s" % how
