"""MDM results.npy: a pickled dict in a .npy (`kpe import --format mdm`):
memo and reference reuse (one big caption or array referenced many times),
huge declared shapes in C and Fortran order, opcode bombs, deep nesting,
memo indices at their limits."""

import os
import pickle
import struct

import numpy as np

from fuzz import text
from fuzz.kinds import Invalid, Kind, corpus_must_extract
from fuzz.npy_format import npy_header

PLACEHOLDER = "Q" * 16


class DeclaredArray:
    """Pickles as a NumPy array whose state declares `shape` and order
    while holding the data of `real`."""

    def __init__(self, real, shape, fortran):
        self.real, self.shape, self.fortran = real, shape, fortran

    def __reduce__(self):
        constructor, args, state = self.real.__reduce__()
        version, _, dtype, _, data = state
        return constructor, args, (version, self.shape, dtype, self.fortran, data)


def results(rng, samples=2, frames=16, texts=None, **extra):
    r = np.random.default_rng(rng.randrange(1 << 30))
    out = {"motion": r.standard_normal((samples, 22, 3, frames)).astype(np.float32),
           "text": texts if texts is not None else ["a person walks"] * samples,
           "lengths": np.array([frames] * samples), "num_samples": samples, "num_repetitions": 1}
    out.update(extra)
    return out


def pickle_bytes(obj):
    return pickle.dumps(np.array(obj, dtype=object), protocol=3)


def results_npy(body):
    return npy_header("|O", ()) + body


class MdmPickle(Kind):
    name = "pickle"
    ext = ".npy"

    def seeds(self, kpe, folder):
        import random
        path = os.path.join(folder, "results.npy")
        np.save(path, np.array(results(random.Random(1), texts=["a person walks", "a person jumps"]), dtype=object),
                allow_pickle=True)
        return [path]

    def commands(self, kpe, path, out_dir, seed):
        # The motions are random normals, not bodies: --no-sanity.
        return [[kpe, "import", path, "-o", os.path.join(out_dir, "out.h5"), "--format", "mdm", "--strict", "-q",
                 "--no-sanity"]]

    def check_accepted(self, kpe, run, out_dir, rerun):
        corpus_must_extract(kpe, run, out_dir, rerun)

    def write_body(self, path, body):
        self.write(path, results_npy(body))

    # ---- structure ----

    def gen_memo_caption(self, rng, path, seed):
        """One big caption memoised once and referenced by every sample."""
        samples = rng.choice((100, 1000))
        size = rng.choice((1 << 16, 1 << 20))
        caption = "a person walks " + "x" * size
        self.write_body(path, pickle_bytes(results(rng, samples=samples, frames=2, texts=[caption] * samples)))
        return "a %d-byte caption referenced by %d samples" % (size, samples)

    def gen_memo_array(self, rng, path, seed):
        """One array memoised once and referenced many times."""
        big = np.zeros(rng.choice((1 << 18, 1 << 20)), dtype=np.float32)
        count = rng.choice((100, 1000, 5000))
        where = rng.choice(("extra", "motion"))
        if where == "extra":
            obj = results(rng, extra=[big] * count)
        else:
            obj = results(rng)
            obj["motion"] = [obj["motion"]] * count
        self.write_body(path, pickle_bytes(obj))
        if where == "motion":
            return "the motion array referenced %d times in a list" % count
        return "a %d-float array referenced %d times" % (big.size, count)

    def gen_huge_shape(self, rng, path, seed):
        """The motion array declares a huge shape, in C or Fortran order."""
        obj = results(rng)
        shape = rng.choice(((2, 22, 3, 10 ** 9), (10 ** 9, 22, 3, 16), (2 ** 62, 22, 3, 16), (2, 22, 3, 2 ** 61),
                            (2 ** 32, 2 ** 32, 3, 16), (2, 22, 3, 0), (2, 22, 3)))
        fortran = rng.random() < 0.5
        obj["motion"] = DeclaredArray(obj["motion"], shape, fortran)
        if rng.random() < 0.3:
            obj["lengths"] = DeclaredArray(obj["lengths"], (10 ** 9,), fortran)
        self.write_body(path, pickle_bytes(obj))
        return "motion declares %s, %s order" % (shape, "Fortran" if fortran else "C")

    def gen_none_bomb(self, rng, path, seed):
        """Millions of NONE opcodes left on the stack before the real pickle."""
        count = rng.choice((1 << 20, 8 << 20, 20 << 20))
        body = pickle_bytes(results(rng))
        self.write_body(path, body[:2] + b"N" * count + body[2:])
        return "%d NONE opcodes" % count

    def gen_deep_nesting(self, rng, path, seed):
        """A caption that is a list nested thousands of levels deep, or a
        stack of a million MARKs."""
        body = pickle_bytes(results(rng, texts=[PLACEHOLDER, "a person jumps"]))
        target = b"X" + struct.pack("<I", len(PLACEHOLDER)) + PLACEHOLDER.encode()
        depth = rng.choice((1000, 100000, 1000000))
        how = rng.choice(("lists", "marks", "tuples"))
        if how == "lists":
            nested = b"]" * depth + b"a" * (depth - 1)
        elif how == "tuples":
            nested = b")" + b"\x85" * depth  # EMPTY_TUPLE, then TUPLE1 of the top, again and again
        else:
            nested = b"(" * depth + b"X\x01\x00\x00\x00x"  # MARKs never closed, then a string
        self.write_body(path, body.replace(target, nested, 1))
        return "%s %d deep" % (how, depth)

    def gen_memo_index(self, rng, path, seed):
        """A memo entry at index 2^32-1 (a memo sized by its largest index),
        or a GET of an index never put."""
        body = pickle_bytes(results(rng))
        how = rng.choice(("put", "get"))
        index = rng.choice((0xFFFFFFFF, 0x7FFFFFFF, 1 << 24, 1000))
        if how == "put":
            prefix = b"N" + b"r" + struct.pack("<I", index) + b"0"
        else:
            prefix = b"j" + struct.pack("<I", index) + b"0"
        self.write_body(path, body[:2] + prefix + body[2:])
        return "LONG_BIN%s %d" % (how.upper(), index)

    def gen_captions(self, rng, path, seed):
        """Captions with NUL, escapes, invalid UTF-8 (patched into the
        pickled UTF-8 bytes), or texts that are not strings."""
        how = rng.choice(("hostile", "invalid-utf8", "not-strings", "count"))
        if how == "hostile":
            caption = text.hostile_string(rng).decode("utf-8", "replace")
            body = pickle_bytes(results(rng, texts=[caption, caption]))
        elif how == "invalid-utf8":
            body = pickle_bytes(results(rng, texts=[PLACEHOLDER, "a person jumps"]))
            body = body.replace(PLACEHOLDER.encode(), b"\xff\xfe\xc0\xaf walks \xed\xa0\x80.", 1)
        elif how == "not-strings":
            body = pickle_bytes(results(rng, texts=[None, 3.5]))
        else:
            body = pickle_bytes(results(rng, texts=["a"] * rng.choice((0, 1, 100000))))
        self.write_body(path, body)
        if how == "hostile" and "\x00" in caption:
            return Invalid("captions: a NUL")
        return "captions: %s" % how

    def gen_counts(self, rng, path, seed):
        """lengths and sample counts at and past their limits."""
        obj = results(rng)
        how = rng.choice(("lengths", "num_samples", "num_repetitions"))
        value = rng.choice((0, -1, 1, 2 ** 31, 2 ** 62, 2 ** 63 - 1, 10 ** 9))
        if how == "lengths":
            obj["lengths"] = np.array([value, 16], dtype=np.int64)
        else:
            obj[how] = value
        self.write_body(path, pickle_bytes(obj))
        return "%s %d" % (how, value)
