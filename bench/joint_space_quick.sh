#!/usr/bin/env bash
# The quick run of bench/joint_space_measurements.py (CTest, label bench): a
# tiny joint-space model (tools/train_joint_space.py, 2 steps of d 16, 1 layer)
# on a few Bandai-Namco dataset-1 clips of ../shared, then every measurement on
# those clips (the test-split check left out: they are not the test split),
# 4 edits and 8 clips of throughput.
#
#   bench/joint_space_quick.sh BUILD_DIR SHARED_DIR WORK_DIR
#
# Exits 77 (skipped) when the shared clips, torch or h5py are absent.
set -euo pipefail
build=$1 shared=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
clips="$shared/motion-samples/bvh/bandai-namco"
[ -d "$clips" ] || { echo "skipped: $clips is absent"; exit 77; }
/usr/bin/python3 -c 'import torch, h5py' 2>/dev/null || { echo "skipped: /usr/bin/python3 has no torch or h5py"; exit 77; }
rm -rf "$work" && mkdir -p "$work/clips"
# Six clips of different motions (30 fps, 3-6 s).
for f in dataset-1_bow_active_001 dataset-1_walk_normal_001 dataset-1_run_active_001 dataset-1_byebye_active_001 \
  dataset-1_dash_active_001 dataset-1_guide_active_001; do
  [ -f "$clips/$f.bvh" ] || { echo "skipped: $clips/$f.bvh is absent"; exit 77; }
  ln -s "$clips/$f.bvh" "$work/clips/"
done
"$build/kpe" import "$work/clips" -o "$work/quick.h5" --force --quiet
"$build/kpe" extract "$work/quick.h5" -o "$work/quick_kp.h5" --force --quiet
export PYTHONPATH="$build/python"
/usr/bin/python3 "$here/../tools/train_joint_space.py" --corpus "$work/quick.h5" --out "$work/run" --steps 2 \
  --batch 4 --d-model 16 --nhead 2 --layers 1 --ff 32 --threads 1 --stats-windows 50 --export "$work/tiny.h5" >/dev/null
exec /usr/bin/python3 "$here/joint_space_measurements.py" --quick --test "$work/quick.h5" --test-kp "$work/quick_kp.h5" \
  --model "$work/tiny.h5" --kpe "$build/kpe" --edits 4 --throughput-clips 8 --work "$work/out"
