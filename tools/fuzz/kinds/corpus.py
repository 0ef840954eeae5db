"""Motion corpora (`kpe info`, `kpe extract`)."""

import os

import h5py
import numpy as np

from fuzz import h5edit, text
from fuzz.kinds import Kind, quiet


def make_corpus(kpe, path, sequences=3):
    quiet([kpe, "sample", "-o", path, "--sequences", str(sequences), "--min-frames", "8", "--max-frames", "20", "--force"])


class Corpus(Kind):
    name = "corpus"
    ext = ".h5"

    def seeds(self, kpe, folder):
        corpus = os.path.join(folder, "corpus.h5")
        make_corpus(kpe, corpus)
        seeds = [corpus]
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
        h5edit.copy(seed, path)
        value = rng.choice(h5edit.ABSURD_NUMBERS)
        h5edit.set_attribute(path, "/", "fps", value)
        return "fps %r" % value

    def gen_sequence_fps(self, rng, path, seed):
        h5edit.copy(seed, path)
        with h5py.File(path, "r+") as f:
            n = len(f["names"])
            values = [rng.choice(h5edit.ABSURD_NUMBERS) for _ in range(n)]
            if "fps" in f:
                del f["fps"]
            f["fps"] = np.array(values, dtype=np.float64)
        return "/fps %r" % values

    def gen_header_strings(self, rng, path, seed):
        h5edit.copy(seed, path)
        item = rng.choice(("skeleton", "units", "up_axis"))
        value = text.hostile_string(rng)
        h5edit.set_attribute(path, "/", item, np.void(value) if b"\x00" in value else value)
        return "%s %r" % (item, value)

    def gen_offsets(self, rng, path, seed):
        h5edit.copy(seed, path)
        with h5py.File(path, "r+") as f:
            offsets = f["offsets"][()].astype(np.int64)
            i = rng.randrange(len(offsets))
            offsets[i] = rng.choice(h5edit.ABSURD_INTEGERS)
            del f["offsets"]
            f["offsets"] = offsets
        return "offsets %s" % offsets.tolist()

    def gen_huge_extent(self, rng, path, seed):
        h5edit.copy(seed, path)
        return h5edit.declare_huge(path, rng.choice(("joints", "offsets", "names")), rng)

    def gen_gzip_bomb(self, rng, path, seed):
        h5edit.copy(seed, path)
        return h5edit.gzip_bomb(path, "joints", rng)

    def gen_names(self, rng, path, seed):
        h5edit.copy(seed, path)
        with h5py.File(path, "r+") as f:
            names = [n for n in f["names"][()]]
            how = rng.choice(("hostile", "duplicate", "long"))
            if how == "hostile":
                names[rng.randrange(len(names))] = text.hostile_string(rng) or b"x"
            elif how == "duplicate":
                names[1] = names[0]
            else:
                names[0] = b"n" * rng.choice((1 << 16, 1 << 20, 8 << 20))
            del f["names"]
            f["names"] = h5edit.string_array(names)
        return "names: %s" % how

    def gen_texts(self, rng, path, seed):
        h5edit.copy(seed, path)
        with h5py.File(path, "r+") as f:
            n = len(f["names"])
            big = rng.choice((1 << 20, 8 << 20))
            how = rng.choice(("hostile", "big"))
            texts = [text.hostile_string(rng) for _ in range(n)] if how == "hostile" else [b"t" * big] * n
            if "texts" in f:
                del f["texts"]
            f["texts"] = h5edit.string_array(texts)
        return "texts: %s" % how
