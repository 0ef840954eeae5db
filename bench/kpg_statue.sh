#!/bin/sh
# The swaying statue and the jitter motion (bench/kpg_statue.py), one motion per
# prompt of kpg.txt, scored by `kpe kpg eval`: KPG accuracy under the paper's sign
# rule against the amplitude criterion. Neither motion does what any prompt asks,
# so a benchmark that rewards them measures noise.
#   bench/kpg_statue.sh [KPE] [KPG_TXT] [WORKDIR]
# The standing pose is the first frame of a Bandai-Namco clip of ../shared when
# present (imported with `kpe import`), else the generator's built pose.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
kpe=${1:-$here/../build/kpe}
prompts=${2:-$here/../../shared/kp-reference/kpg.txt}
work=${3:-$(mktemp -d)}
python=/usr/bin/python3
clip=$here/../../shared/motion-samples/bvh/bandai-namco/dataset-1_bow_active_001.bvh
pose=
if [ -f "$clip" ]; then
  "$kpe" import "$clip" -o "$work/pose.h5" --force -q > /dev/null 2>&1
  pose="--pose $work/pose.h5"
fi
for kind in sway jitter; do
  # shellcheck disable=SC2086
  "$python" "$here/kpg_statue.py" --prompts "$prompts" --kind $kind -o "$work/$kind.h5" $pose --force > /dev/null
  "$kpe" kpg eval --motions "$work/$kind.h5" --device cpu -o "$work/$kind.json" --force -q > /dev/null
  for criterion in amplitude adaptive; do
    "$kpe" kpg eval --motions "$work/$kind.h5" --device cpu --criterion $criterion -o "$work/$kind-$criterion.json" --force -q > /dev/null
  done
  "$python" - "$kind" "$work/$kind.json" "$work/$kind-adaptive.json" <<'PY'
import json, sys
kind, sign, adaptive = sys.argv[1], json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
# Prompts whose every clause is a motion (no relation: relation texts say "is").
moving = [s for s in sign["samples"] if s["hit"] is not None and " is " not in s["prompt"]]
share = lambda key: 100.0 * sum(bool(s[key]) for s in moving) / max(1, len(moving))
print(f"{kind:7s} sign {100 * sign['accuracy']:5.2f}%  amplitude {100 * sign['accuracy_amplitude']:5.2f}%  "
      f"adaptive {100 * adaptive['accuracy_amplitude']:5.2f}%  over {sign['evaluated']} prompts; "
      f"motion-only prompts ({len(moving)}): sign {share('hit'):5.2f}%  amplitude {share('hit_amplitude'):5.2f}%")
PY
done
