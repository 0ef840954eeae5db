#!/usr/bin/env python3
"""`kpe kpg eval` of two kpe builds on the same input: the outputs (JSON, CSV, Markdown)
are identical apart from the fields the newer one adds (issue 21's amplitude criterion:
accuracy_amplitude, criterion, per-key accuracy_amplitude, the samples' hit_amplitude and
amplitude, the CSV's last two columns, the Markdown row's second column).

  /usr/bin/python3 bench/kpg_eval_added_fields.py OLD_KPE NEW_KPE --motions GEN.h5 [kpg eval options]

JSON is compared key by key in order, numbers as the text they were written as; exits 1
naming the first output that differs.
"""
import csv
import json
import subprocess
import sys
import tempfile

ADDED_TOP = {"accuracy_amplitude", "criterion"}
ADDED_SAMPLE = {"hit_amplitude", "amplitude"}


def without_added(tree, path=()):
    """`tree` (objects as lists of (key, value)) without the added keys."""
    if isinstance(tree, list) and tree and all(isinstance(p, tuple) for p in tree):
        out = []
        for k, v in tree:
            if not path and k in ADDED_TOP:
                continue
            if len(path) == 2 and path[0] in ("per_type", "per_category") and k == "accuracy_amplitude":
                continue
            if path == ("samples",) and k in ADDED_SAMPLE:
                continue
            out.append((k, without_added(v, path + (k,))))
        return out
    if isinstance(tree, list):
        return [without_added(v, path) for v in tree]
    return tree


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f, object_pairs_hook=lambda p: [tuple(x) for x in p], parse_float=str, parse_int=str)


def rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.reader(f))


def run(kpe, args, out):
    subprocess.run([kpe, "kpg", "eval", *args, "-o", out + ".json", "--csv", out + ".csv", "--markdown", out + ".md",
                    "--force", "-q"], check=True, stdout=subprocess.DEVNULL)


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    old_kpe, new_kpe, args = sys.argv[1], sys.argv[2], sys.argv[3:]
    with tempfile.TemporaryDirectory() as tmp:
        old, new = tmp + "/old", tmp + "/new"
        run(old_kpe, args, old)
        run(new_kpe, args, new)
        if load(old + ".json") != without_added(load(new + ".json")):
            sys.exit("JSON differs apart from the added fields")
        new_rows = rows(new + ".csv")
        if new_rows[0][-2:] != ["hit_amplitude", "amplitude"] or rows(old + ".csv") != [r[:-2] for r in new_rows]:
            sys.exit("CSV differs apart from the added columns")
        with open(old + ".md") as a, open(new + ".md") as b:
            cut = ["|".join(c for i, c in enumerate(line.split("|")) if i != 2) for line in b.read().splitlines()]
            if a.read().splitlines() != cut:
                sys.exit("Markdown differs apart from the added column")
    print("identical apart from the added fields:", " ".join(args))


if __name__ == "__main__":
    main()
