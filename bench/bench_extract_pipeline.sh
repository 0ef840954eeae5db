#!/usr/bin/env bash
# Whole `kpe extract` runs (HDF5 read, conform, extract, compress, write) over
# a sample corpus, per device and compression mode. Prints kpe's own summary:
# total frames/s and each stage's busy time.
set -euo pipefail
usage() { echo "usage: bench/bench_extract_pipeline.sh [BUILD_DIR (default build)] [SEQUENCES (default 16384)]"; }
case "${1:-}" in -h|--help) usage; exit 0 ;; esac
build=${1:-build}
sequences=${2:-16384}
kpe="$build/kpe"
[ -x "$kpe" ] || { echo "bench_extract_pipeline: $kpe not built" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export LP_NUM_THREADS=${LP_NUM_THREADS:-$(nproc)}
"$kpe" sample -o "$work/corpus.h5" --sequences "$sequences" --seed 7
for device in cpu vulkan; do
  for compression in scaleoffset scaleoffset+gzip none; do
    echo "== device $device, compression $compression"
    "$kpe" extract "$work/corpus.h5" -o "$work/kp.h5" --device "$device" --compression "$compression" --force --quiet
    ls -l "$work/kp.h5" | awk '{printf "  file size %.1f MB\n", $5 / 1e6}'
  done
done
