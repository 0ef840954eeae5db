"""Joint arrays: `.npy` and `.npz` (`kpe import --format npy --strict`):
huge declared shapes, headers at their limits, compressed bombs."""

import io
import os
import struct
import zipfile

import numpy as np

from fuzz import h5edit, text
from fuzz.kinds import Kind, corpus_must_extract
from fuzz.npy_format import npy_file, npy_header

# Shapes a header declares: at and past the limits, products that overflow.
HUGE_SHAPES = ((2 ** 63 - 1, 22, 3), (2 ** 62, 17, 3), (2 ** 32, 2 ** 32, 3), (1, 2 ** 61, 22, 3),
               (10 ** 12, 22, 3), (3, 2 ** 31, 3), (12, 22, 2 ** 62), (0, 22, 3), (12, 0, 3), (12, 22, 3, 1, 1),
               (2 ** 64, 22, 3), (-12, 22, 3), (12, 22, 3) * 20)
_bombs = {}  # zip files by inflated size, made once
DESCRS = ("<f4", ">f4", "<f8", "<f2", "<i8", "|u1", "|O", "<c8", "|V12", "<U4", "|b1", "f4", "<f16", "<f4\x00")


def joints(rng):
    return np.random.default_rng(rng.randrange(1 << 30)).standard_normal((12, 22, 3)).astype(np.float32)


def header_mutant(rng):
    """A .npy whose header declares what its data is not."""
    data = joints(rng).tobytes()
    how = rng.choice(("shape", "shape", "descr", "fortran", "version", "long-header", "hostile-header"))
    if how == "shape":
        shape = rng.choice(HUGE_SHAPES)
        return npy_file("<f4", shape, data, fortran=rng.random() < 0.5), "shape %s" % (shape,)
    if how == "descr":
        descr = rng.choice(DESCRS)
        return npy_file(descr, (12, 22, 3), data), "descr %r" % descr
    if how == "fortran":
        return npy_file("<f4", (12, 22, 3), data, fortran=True), "fortran order"
    if how == "version":
        version = rng.choice((2, 3, 4, 0, 255))
        return npy_file("<f4", (12, 22, 3), data, version=version), "version %d" % version
    if how == "long-header":
        pad = rng.choice((60000, 65500, 1 << 20))
        raw = b"{'descr': '<f4', 'fortran_order': False, 'shape': (12, 22, 3), " + b" " * pad + b"}"
        return npy_header(None, None, raw_dict=raw, version=1 if pad < 65000 else 2) + data, "header of %d bytes" % pad
    raw = b"{'descr': '<f4', 'fortran_order': False, 'shape': (12, 22, 3), '" + text.hostile_string(rng) + b"': 1}"
    return npy_header(None, None, raw_dict=raw) + data, "hostile header key"


class ArrayKind(Kind):
    """Imported with --format npy: each accepted file's corpus must extract.
    The joints are random normals, not bodies: --no-sanity lets the readers'
    accepted path be fuzzed too."""

    def commands(self, kpe, path, out_dir, seed):
        return [[kpe, "import", path, "-o", os.path.join(out_dir, "out.h5"), "--format", "npy", "--strict", "-q",
                 "--no-sanity"]]

    def check_accepted(self, kpe, run, out_dir, rerun):
        corpus_must_extract(kpe, run, out_dir, rerun)


class Npy(ArrayKind):
    name = "npy"
    ext = ".npy"

    def seeds(self, kpe, folder):
        import random
        path = os.path.join(folder, "motion.npy")
        np.save(path, joints(random.Random(1)))
        return [path]

    def gen_header(self, rng, path, seed):
        data, how = header_mutant(rng)
        with open(path, "wb") as f:
            f.write(data)
        return how

    def gen_values(self, rng, path, seed):
        values = joints(rng)
        how = rng.choice((np.nan, np.inf, 1e38, -np.inf))
        values.flat[rng.randrange(values.size)] = how
        np.save(path, values)
        return "a value %r" % how


def inflating_npy(size):
    """A .npy member of `size` bytes of zeros, as a zip member's bytes (held
    here once, compressed as they are generated)."""
    frames = size // (22 * 3 * 4)
    return npy_header("<f4", (frames, 22, 3)), frames * 22 * 3 * 4


class Npz(ArrayKind):
    name = "npz"
    ext = ".npz"

    def seeds(self, kpe, folder):
        import random
        rng = random.Random(1)
        seeds = [os.path.join(folder, "motion.npz"), os.path.join(folder, "compressed.npz")]
        np.savez(seeds[0], joints=joints(rng))
        np.savez_compressed(seeds[1], joints=joints(rng))
        return seeds

    def gen_member_header(self, rng, path, seed):
        data, how = header_mutant(rng)
        with zipfile.ZipFile(path, "w", rng.choice((zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED))) as z:
            z.writestr("joints.npy", data)
        return "member " + how

    def gen_bomb(self, rng, path, seed):
        """A deflated member inflating to 256 MB-1 GB (a valid array of zeros)."""
        size = rng.choice((256 << 20, 1 << 30))
        if size not in _bombs:
            header, body = inflating_npy(size)
            buffer = io.BytesIO()
            with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as z:
                with z.open("joints.npy", "w", force_zip64=True) as member:
                    member.write(header)
                    block = bytes(1 << 20)
                    for _ in range(body >> 20):
                        member.write(block)
                    member.write(bytes(body & ((1 << 20) - 1)))
            _bombs[size] = buffer.getvalue()
        with open(path, "wb") as f:
            f.write(_bombs[size])
        return "a member inflating to %d MB" % (size >> 20)

    def gen_lying_sizes(self, rng, path, seed):
        """Zip sizes that lie: the central directory says a member is small
        (or huge) whatever its data holds."""
        with open(seed, "rb") as f:
            data = bytearray(f.read())
        at = data.rfind(b"PK\x01\x02")
        value = rng.choice((0, 1, 0xFFFFFFFF, 0x7FFFFFFF, 100))
        field = rng.choice((20, 24))  # compressed, uncompressed size
        struct.pack_into("<I", data, at + field, value)
        with open(path, "wb") as f:
            f.write(bytes(data))
        return "central size field +%d = %d" % (field, value)

    def gen_members(self, rng, path, seed):
        """Many members, duplicate names, hostile names, absurd fps."""
        how = rng.choice(("many", "duplicate", "names", "fps"))
        with zipfile.ZipFile(path, "w") as z:
            buffer = io.BytesIO()
            np.save(buffer, joints(rng))
            if how == "many":
                for i in range(rng.choice((1000, 20000))):
                    z.writestr("m%d.npy" % i, buffer.getvalue())
            elif how == "duplicate":
                z.writestr("joints.npy", buffer.getvalue())
                z.writestr("joints.npy", buffer.getvalue())
            elif how == "names":
                z.writestr(text.hostile_string(rng).decode("latin-1") + ".npy", buffer.getvalue())
            else:
                z.writestr("joints.npy", buffer.getvalue())
                fps = io.BytesIO()
                value = rng.choice(h5edit.ABSURD_NUMBERS)
                np.save(fps, np.array(value))
                z.writestr("fps.npy", fps.getvalue())
                how = "fps %r" % value
        return how
