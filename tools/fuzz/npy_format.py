"""Writing .npy headers by hand: shapes, dtypes and orders a file declares
whatever it holds."""

import struct


def npy_header(descr, shape, fortran=False, version=1, raw_dict=None, pad_to=64):
    """The magic, version, header length and header dict of a .npy file."""
    if raw_dict is None:
        shape_text = "(%s)" % "".join("%d," % s for s in shape) if len(shape) == 1 else "(%s)" % ", ".join(
            str(s) for s in shape)
        raw_dict = ("{'descr': %r, 'fortran_order': %s, 'shape': %s, }"
                    % (descr, "True" if fortran else "False", shape_text)).encode("latin-1")
    size_field = 2 if version == 1 else 4
    base = 6 + 2 + size_field
    total = base + len(raw_dict) + 1
    padding = (-total) % pad_to
    header = raw_dict + b" " * padding + b"\n"
    length = struct.pack("<H" if version == 1 else "<I", len(header))
    return b"\x93NUMPY" + bytes((version, 0)) + length + header


def npy_file(descr, shape, data, fortran=False, version=1):
    return npy_header(descr, shape, fortran, version) + data
