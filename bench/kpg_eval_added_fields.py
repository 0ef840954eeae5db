"""Compare kpg eval outputs of main's kpe and this branch's: identical apart from the added fields."""
import csv, io, json, subprocess, sys

ADDED_TOP = {"accuracy_amplitude", "criterion"}
ADDED_SAMPLE = {"hit_amplitude", "amplitude"}

def strip(pairs_tree, path=()):
    # pairs_tree: list of (key, value) from object_pairs_hook=list
    if isinstance(pairs_tree, list) and pairs_tree and all(isinstance(p, tuple) for p in pairs_tree):
        out = []
        for k, v in pairs_tree:
            if len(path) == 0 and k in ADDED_TOP: continue
            if len(path) == 2 and path[0] in ("per_type", "per_category") and k == "accuracy_amplitude": continue
            if len(path) == 1 and path[0] == "samples" and k in ADDED_SAMPLE: continue
            out.append((k, strip(v, path + (k,))))
        return out
    if isinstance(pairs_tree, list):
        return [strip(v, path) for v in pairs_tree]
    return pairs_tree

def load(text):
    return json.loads(text, object_pairs_hook=lambda p: [tuple(x) for x in p], parse_float=str, parse_int=str)

def run(kpe, args, out):
    subprocess.run([kpe, "kpg", "eval", *args, "-o", out + ".json", "--csv", out + ".csv", "--markdown", out + ".md",
                    "--force", "-q", "--device", "cpu", "--threads", "2"], check=True, stdout=subprocess.DEVNULL)

main_kpe, new_kpe = sys.argv[1], sys.argv[2]
args = sys.argv[3:]
run(main_kpe, args, "/tmp/h1/cmp_main")
run(new_kpe, args, "/tmp/h1/cmp_new")
a, b = open("/tmp/h1/cmp_main.json").read(), open("/tmp/h1/cmp_new.json").read()
ja, jb = load(a), strip(load(b))
assert ja == jb, "JSON differs"
rows_a = list(csv.reader(io.StringIO(open("/tmp/h1/cmp_main.csv", newline="").read())))
rows_b = list(csv.reader(io.StringIO(open("/tmp/h1/cmp_new.csv", newline="").read())))
assert rows_b[0][-2:] == ["hit_amplitude", "amplitude"]
assert rows_a == [r[:-2] for r in rows_b], "CSV differs"
# The CSV bytes: main's file equals ours with the two added fields cut from each record.
md_a = open("/tmp/h1/cmp_main.md").read().splitlines()
md_b = [ "|".join(c for i, c in enumerate(l.split("|")) if i != 2) for l in open("/tmp/h1/cmp_new.md").read().splitlines()]
assert md_a == md_b, ("markdown differs", md_a, md_b)
n = sum(1 for _ in ja if _[0] == "samples")
print("identical apart from the added fields:", " ".join(args), "(%d bytes of JSON from main)" % len(a))
