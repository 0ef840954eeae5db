#!/usr/bin/env bash
# `kpe extract --memory 16` over the same ~1 M-frame corpus with /joints in
# different layouts, written by h5py as users' scripts do: contiguous; gzip
# chunks of 4,096 and 200,000 whole frames; h5py's own chunks for a gzip
# dataset (`compression="gzip"` alone: one joint coordinate per chunk); and
# 200,000-frame chunks with the shuffle filter. kpe reads every gzip layout
# with DeflateChunkReader (rows of chunks inflated on the pool, one row
# ahead); the last column is h5py reading the whole /joints in one call,
# HDF5's own serial inflate, for comparison.
# Prints seconds per layout and the ratio to contiguous. Every layout's KP
# file must equal the contiguous one's (tools/compare_h5.py: every dataset,
# every root attribute but the source file's name); a difference is printed
# and the script exits 1 after the table. Needs Debian's /usr/bin/python3
# with h5py (exits 77, skipped, without it).
set -euo pipefail
name=bench_extract_chunking
usage() { echo "usage: bench/bench_extract_chunking.sh [BUILD_DIR (default build)] [SEQUENCES (default 6000, ~1 M frames)] [MEMORY_MB (default 16)]"; }
case "${1:-}" in -h|--help) usage; exit 0 ;; esac
build=${1:-build}
sequences=${2:-6000}
memory=${3:-16}
kpe="$build/kpe"
python=/usr/bin/python3
[ -x "$kpe" ] || { echo "$name: $kpe not built" >&2; exit 1; }
"$python" -c "import h5py" 2>/dev/null || { echo "$name: no $python with h5py: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$kpe" sample -o "$work/contiguous.h5" --sequences "$sequences" --seed 7

# Copies a corpus with /joints rewritten as gzip (level 4) chunks of CHUNK
# whole frames ("auto": h5py's choice), shuffled first if SHUFFLE is 1.
rechunk() {
  "$python" - "$work/contiguous.h5" "$1" "$2" "$3" <<'PY'
import sys, h5py
src, dst, chunk, shuffle = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4] == "1"
with h5py.File(src, "r") as a, h5py.File(dst, "w") as b:
    for key, value in a.attrs.items():
        b.attrs[key] = value
    for name in a:
        if name == "joints":
            joints = a[name][()]
            chunks = None if chunk == "auto" else (min(int(chunk), len(joints)),) + joints.shape[1:]
            b.create_dataset(name, data=joints, chunks=chunks, compression="gzip", compression_opts=4,
                             shuffle=shuffle)
        else:
            a.copy(name, b)
PY
}
rechunk "$work/gzip4096.h5" 4096 0
rechunk "$work/gzip200000.h5" 200000 0
rechunk "$work/gzip-h5py.h5" auto 0
rechunk "$work/shuffle200000.h5" 200000 1
frames=$("$python" -c "import h5py,sys; print(h5py.File(sys.argv[1])['joints'].shape[0])" "$work/contiguous.h5")
echo "$frames frames, $sequences sequences, --memory $memory, --device cpu"

base=""
differing=0
for layout in contiguous gzip4096 gzip200000 gzip-h5py shuffle200000; do
  start=$(date +%s.%N)
  "$kpe" extract "$work/$layout.h5" -o "$work/kp-$layout.h5" --device cpu --memory "$memory" --force --quiet >/dev/null
  seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  [ -z "$base" ] && base=$seconds
  floor=$("$python" -c "import h5py, sys, time; f = h5py.File(sys.argv[1]); t = time.time(); f['joints'][()]; print(time.time() - t)" "$work/$layout.h5")
  awk -v l="$layout" -v s="$seconds" -v b="$base" -v f="$floor" \
    'BEGIN { printf "  %-14s %7.2f s  %5.2fx contiguous   (h5py whole read %.2f s)\n", l, s, s / b, f }'
  if [ "$layout" != contiguous ] &&
    ! "$python" "$(dirname "$0")/../tools/compare_h5.py" "$work/kp-contiguous.h5" "$work/kp-$layout.h5" \
      --ignore-attr source >"$work/differences" 2>&1; then
    echo "$name: the KP file of $layout differs from the contiguous one's:" >&2
    cat "$work/differences" >&2
    differing=1
  fi
done
exit $differing
