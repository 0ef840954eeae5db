"""Structure edits of an HDF5 file with h5py: attributes at and past their
limits, datasets whose declared extent is far beyond what they store,
gzip chunks that inflate to a gigabyte, strings that are not what they seem."""

import shutil
import zlib

import h5py
import numpy as np

from fuzz import text

# A number attribute or dataset value at or past its limits.
ABSURD_NUMBERS = (0.0, -1.0, float("nan"), float("inf"), -float("inf"), 1e-320, 1e-7, 1e308, 2.0 ** 63,
                  2.0 ** 31, -2.0 ** 31, 1e18, 0.5)
ABSURD_INTEGERS = (0, -1, 1, 2 ** 31 - 1, 2 ** 31, 2 ** 32 + 1, 2 ** 62, 2 ** 63 - 1, -2 ** 63, 10 ** 9, 10 ** 12)
# A declared length at and past the limits (frames, rows, elements).
HUGE_EXTENTS = (2 ** 31, 10 ** 9, 10 ** 12, 140_000_000_000_000_000, 2 ** 62, 2 ** 63 - 1)

_bombs = {}


def copy(src, dst):
    shutil.copyfile(src, dst)


def set_attribute(path, item, name, value):
    """Sets an attribute; bytes holding a NUL (which HDF5 strings cannot) as an opaque value."""
    if isinstance(value, bytes) and b"\x00" in value:
        value = np.void(value)
    with h5py.File(path, "r+") as f:
        f[item].attrs[name] = value


def string_array(values):
    """Variable-length strings, or fixed-length ones where a value holds a
    NUL (which variable-length HDF5 strings cannot)."""
    if any(b"\x00" in (v if isinstance(v, bytes) else v.encode()) for v in values):
        return np.array([v if isinstance(v, bytes) else v.encode() for v in values])
    return np.array(values, dtype=h5py.string_dtype())


def replace(f, name, values):
    """Dataset `name` of the open file f now holds `values` (any shape and type)."""
    if name in f:
        del f[name]
    f[name] = values


def absurd_offsets(path, rng):
    """One entry of /offsets at or past the limits (negative, past the frames, 2^63-1)."""
    with h5py.File(path, "r+") as f:
        offsets = f["offsets"][()].astype(np.int64)
        offsets[rng.randrange(len(offsets))] = rng.choice(ABSURD_INTEGERS)
        replace(f, "offsets", offsets)
    return "offsets %s" % offsets.tolist()


def damage_names(path, rng, name="names"):
    """A string dataset of names made hostile (escapes, NUL, invalid UTF-8),
    with a duplicate, a megabyte-long entry or one entry too few."""
    with h5py.File(path, "r+") as f:
        names = list(f[name][()])
        how = rng.choice(("hostile", "hostile", "duplicate", "long", "fewer"))
        if how == "hostile":
            names[rng.randrange(len(names))] = text.hostile_string(rng) or b"x"
        elif how == "duplicate":
            names[1] = names[0]
        elif how == "long":
            names[0] = b"n" * rng.choice((1 << 16, 1 << 20))
        else:
            names = names[:-1]
        replace(f, name, string_array(names))
    return "/%s %s: %r" % (name, how, names[0][:40])


def declare_huge(path, name, rng):
    """`name` replaced by a chunked dataset of the same type whose first
    extent is huge and whose chunks are never written (fill values): a file
    of kilobytes declaring terabytes."""
    with h5py.File(path, "r+") as f:
        old = f[name]
        shape, dtype = old.shape, old.dtype
        del f[name]
        first = rng.choice(HUGE_EXTENTS)
        if not shape:
            shape = (1,)
        new_shape = (first,) + tuple(shape[1:])
        chunk = (min(first, 4096),) + tuple(max(1, s) for s in shape[1:])
        f.create_dataset(name, shape=new_shape, maxshape=(None,) + tuple(shape[1:]), dtype=dtype, chunks=chunk)
    return "%s declares %s" % (name, new_shape)


def deflated_zeros(size):
    """zlib stream of `size` zero bytes, compressed in pieces (never held whole)."""
    if size not in _bombs:
        z = zlib.compressobj(9)
        block = bytes(1 << 20)
        parts = [z.compress(block) for _ in range(size >> 20)]
        parts.append(z.compress(bytes(size & ((1 << 20) - 1))))
        parts.append(z.flush())
        _bombs[size] = b"".join(parts)
    return _bombs[size]


def gzip_bomb(path, name, rng):
    """`name` replaced by a gzip-chunked dataset whose one written chunk
    inflates to 256 MB-1 GB of zeros."""
    with h5py.File(path, "r+") as f:
        old = f[name]
        shape, dtype = old.shape, old.dtype
        del f[name]
        row = int(np.prod(shape[1:], dtype=np.int64)) * dtype.itemsize
        chunk_bytes = rng.choice((256 << 20, 1 << 30))
        rows = chunk_bytes // row
        d = f.create_dataset(name, shape=(rows,) + tuple(shape[1:]), maxshape=(None,) + tuple(shape[1:]),
                             dtype=dtype, chunks=(rows,) + tuple(shape[1:]), compression="gzip")
        d.id.write_direct_chunk((0,) * len(shape), deflated_zeros(rows * row))
    return "%s: one gzip chunk of %d rows (%d MB inflated)" % (name, rows, rows * row >> 20)
