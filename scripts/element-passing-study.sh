#!/usr/bin/env bash
# Element-passing mesh study (docs/coupled-model.md, "Element passing"): the paper's sleeper case
# (Model I, 300 km/h, 0.7 s) with the Euler-Bernoulli and the Timoshenko rail at rail element
# lengths 0.2, 0.1 and 0.05 m; prints the first wheel's normal and lateral force amplitudes at
# the sleeper harmonics k V / 0.6 m, k = 1..12, and the CPU time of each run. Needs a built
# release preset. About 4 CPU minutes. Usage: bash scripts/element-passing-study.sh
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/element-passing
mkdir -p $out
for beam in euler-bernoulli timoshenko; do
  for le in 0.2 0.1 0.05; do
    d=$out/$beam-$le
    /usr/bin/time -f "$d: %U s user" ./build/release/railflex run \
      cases/paper/sleeper-300-model1.toml --out $d --quiet \
      --set track.rail.beam=\"$beam\" --set track.rail.element_length=$le
  done
done
/usr/bin/python3 scripts/line_amplitudes.py $out/*-0.*
