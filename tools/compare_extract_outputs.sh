#!/usr/bin/env bash
# Checks that two kpe binaries extract the same Kinematic Phrases: the
# built-in sample corpus and a ~1 M-frame one, both devices, both profiles,
# with and without --indicators, every dataset compared by tools/compare_h5.py.
# For refactors that must not change outputs (build the old commit beside the
# new one first).
#   tools/compare_extract_outputs.sh OLD_KPE NEW_KPE [WORKDIR]
set -euo pipefail
if [ $# -lt 2 ] || [ "$1" = -h ] || [ "$1" = --help ]; then
  sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
old=$1 new=$2 dir=${3:-$(mktemp -d)}
compare="$(dirname "$0")/compare_h5.py"
mkdir -p "$dir"
"$old" sample -o "$dir/sample.h5" --force >/dev/null
"$old" sample -o "$dir/big.h5" --sequences 6030 --force >/dev/null
status=0
for corpus in sample big; do
  for device in cpu vulkan; do
    for profile in paper official; do
      for indicators in "" --indicators; do
        args=("$dir/$corpus.h5" --device "$device" --profile "$profile" $indicators --force --quiet)
        LP_NUM_THREADS=2 "$old" extract "${args[@]}" -o "$dir/old.h5" >/dev/null
        LP_NUM_THREADS=2 "$new" extract "${args[@]}" -o "$dir/new.h5" >/dev/null
        printf '%s %s %s %s: ' "$corpus" "$device" "$profile" "${indicators:-classes}"
        /usr/bin/python3 "$compare" "$dir/old.h5" "$dir/new.h5" --ignore-attr engine_version --ignore-attr source ||
          status=1
      done
    done
  done
done
exit $status
