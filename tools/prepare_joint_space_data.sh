#!/usr/bin/env bash
# The joint space's data (issue 20): the train and test corpora and their KP.
#
#   tools/prepare_joint_space_data.sh DATASET1_DIR DATASET2_DIR CMU_DIR OUT_DIR
#
# DATASET1_DIR: Bandai-Namco dataset-1's BVH (../shared/motion-samples/bvh/bandai-namco);
# DATASET2_DIR: Bandai-Namco dataset-2's data folder (2,902 BVH), e.g. from a clone of
#   BandaiNamcoResearchInc/Bandai-Namco-Research-Motiondataset:
#   git --git-dir=REPO archive HEAD dataset/Bandai-Namco-Research-Motiondataset-2/data | tar -x -C DIR
# CMU_DIR: CMU BVH clips (../shared/motion-samples/bvh/cmu).
# OUT_DIR gets sources/{train,test}/ (symbolic links naming each split's files),
# train.h5 and test.h5 (kpe import) and train_kp.h5 and test_kp.h5 (kpe extract).
# The test split is the dataset-2 files whose trailing number is a multiple of 10
# (..._010.bvh, ..._020.bvh: 262 files); it is never used for training or selection.
# The kpe binary is $KPE, else build/kpe. The data is CC BY-NC 4.0 (Bandai-Namco); never
# commit it.
set -euo pipefail
if [ $# -ne 4 ]; then
  echo "usage: $0 DATASET1_DIR DATASET2_DIR CMU_DIR OUT_DIR" >&2
  exit 2
fi
d1=$1 d2=$2 cmu=$3 out=$4
kpe=${KPE:-build/kpe}
for dir in "$d1" "$d2" "$cmu"; do
  [ -d "$dir" ] || { echo "$0: $dir: not a folder" >&2; exit 1; }
done
[ -x "$kpe" ] || { echo "$0: $kpe: no kpe binary (build it, or set KPE)" >&2; exit 1; }

# Symbolic links, so that a motion's name (its path below the split's folder) says its
# source: dataset-1/..., dataset-2/..., cmu/...
rm -rf "$out/sources"
mkdir -p "$out/sources/train/dataset-1" "$out/sources/train/dataset-2" "$out/sources/train/cmu" \
  "$out/sources/test/dataset-2"
link_all() {  # FOLDER TARGET: every .bvh of FOLDER linked into TARGET
  find "$(realpath "$1")" -maxdepth 1 -name '*.bvh' -print0 | sort -z |
    while IFS= read -r -d '' f; do ln -s "$f" "$2/"; done
}
link_all "$d1" "$out/sources/train/dataset-1"
link_all "$cmu" "$out/sources/train/cmu"
find "$(realpath "$d2")" -maxdepth 1 -name '*.bvh' -print0 | sort -z |
  while IFS= read -r -d '' f; do
    number=$(basename "$f" .bvh | grep -oE '[0-9]+$' || true)
    [ -n "$number" ] || { echo "$0: $f: no trailing number to split on" >&2; exit 1; }
    if [ $((10#$number % 10)) -eq 0 ]; then ln -s "$f" "$out/sources/test/dataset-2/"
    else ln -s "$f" "$out/sources/train/dataset-2/"; fi
  done
echo "train: $(find "$out/sources/train" -name '*.bvh' | wc -l) files, test: $(find "$out/sources/test" -name '*.bvh' | wc -l) files"

for split in train test; do
  "$kpe" import "$out/sources/$split" -o "$out/$split.h5" --force --quiet
  "$kpe" extract "$out/$split.h5" -o "$out/${split}_kp.h5" --force --quiet
  "$kpe" info "$out/$split.h5"
done
