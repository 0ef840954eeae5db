#!/usr/bin/env bash
# Whole `kpe extract` runs (HDF5 read, conform, extract, compress, write) over
# a sample corpus, per device and compression mode. Prints kpe's own summary:
# total frames/s and each stage's busy time. Before timing, `kpe verify`
# checks the Vulkan device against the CPU reference on the same corpus.
# Without a Vulkan device only the CPU runs are made, unless CI is set (then
# that is a failure). --quick: scaleoffset only, for the `bench` CTest label.
set -euo pipefail
name=bench_extract_pipeline
usage() { echo "usage: bench/bench_extract_pipeline.sh [--quick] [BUILD_DIR (default build)] [SEQUENCES (default 16384)]"; }
compressions="scaleoffset scaleoffset+gzip none"
case "${1:-}" in
  -h|--help) usage; exit 0 ;;
  --quick) compressions=scaleoffset; shift ;;
esac
build=${1:-build}
sequences=${2:-16384}
kpe="$build/kpe"
[ -x "$kpe" ] || { echo "$name: $kpe not built" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export LP_NUM_THREADS=${LP_NUM_THREADS:-$(nproc)}
"$kpe" sample -o "$work/corpus.h5" --sequences "$sequences" --seed 7

devices=cpu
if "$kpe" info --devices >/dev/null 2>&1; then
  devices="cpu vulkan"
  if ! "$kpe" verify "$work/corpus.h5" --device vulkan --quiet >"$work/verify.txt"; then
    cat "$work/verify.txt"
    echo "$name: check failed: kpe verify $work/corpus.h5: Vulkan classes differ from the CPU reference outside the 1e-6 margin" >&2
    exit 1
  fi
  echo "checked: kpe verify finds the Vulkan classes equal to the CPU reference outside the 1e-6 margin"
elif [ -n "${CI:-}" ]; then
  echo "$name: no Vulkan device (CI is set, so a missing device is a failure)" >&2
  exit 1
else
  echo "$name: no Vulkan device: the Vulkan runs are skipped (set CI=1 to make this a failure)"
fi

for device in $devices; do
  for compression in $compressions; do
    echo "== device $device, compression $compression"
    "$kpe" extract "$work/corpus.h5" -o "$work/kp.h5" --device "$device" --compression "$compression" --force --quiet
    ls -l "$work/kp.h5" | awk '{printf "  file size %.1f MB\n", $5 / 1e6}'
  done
done
