#!/usr/bin/env python3
"""Compare the datasets and root attributes of two HDF5 files.

Usage: /usr/bin/python3 tools/compare_h5.py A.h5 B.h5 [--ignore-attr NAME ...]

Exits 0 when every dataset has the same dtype, shape and values in both files and
every root attribute not ignored is equal; else prints what differs and exits 1.
Refactors that must not change outputs compare the old and the new binary's files
with it (the files' own bytes differ: HDF5 stores chunks in the order they arrive).
"""
import argparse
import sys

import h5py
import numpy as np


def datasets(f):
    found = {}
    f.visititems(lambda name, obj: found.__setitem__(name, obj) if isinstance(obj, h5py.Dataset) else None)
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--ignore-attr", action="append", default=[], help="root attribute to skip")
    args = parser.parse_args()
    with h5py.File(args.a, "r") as a, h5py.File(args.b, "r") as b:
        da, db = datasets(a), datasets(b)
        differ = [n + " (missing in one)" for n in sorted(set(da) ^ set(db))]
        for name in sorted(set(da) & set(db)):
            x, y = da[name][()], db[name][()]
            if x.dtype != y.dtype or x.shape != y.shape or not np.array_equal(x, y):
                differ.append(name)
        for key in sorted((set(a.attrs) | set(b.attrs)) - set(args.ignore_attr)):
            if key not in a.attrs or key not in b.attrs or not np.array_equal(a.attrs[key], b.attrs[key]):
                differ.append("@" + key)
        if differ:
            print("differ: " + " ".join(differ))
            return 1
        print("identical: " + " ".join(sorted(set(da))))
        return 0


if __name__ == "__main__":
    sys.exit(main())
