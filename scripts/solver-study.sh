#!/bin/bash
# Worked solver study (docs/solver-comparison.md, "Worked study on a coupled case"):
# every integrator at every setting on a coupled vehicle-track case, against an IDA
# reference, then the work-precision figures and the cheapest run at 1 % and 0.01 %.
#
#   scripts/solver-study.sh [CASE] [T_END] [OUT] [NAME]
#     CASE   default cases/examples/rigid-irr1-300-model4.toml (rigid rails; the FE-track
#            paper case is cases/paper/sleeper-300-model4.toml once the FE track is coupled)
#     T_END  simulated time [s], default 0.1
#     OUT    output folder, default out/solver-study
#     NAME   figure name, default the case's stem: docs/figures/compare_<NAME>[_dynamic].png
# Environment: SOLVERS, TOLS, STEPS, REFERENCE (as below), EXTRA (more `railflex compare`
# options, e.g. "--set track.sleeper.count=120 --max-cpu 60").
# Needs build/release/railflex (cmake --build build/release --target railflex).
#
# The FE-track study of docs/solver-comparison.md:
#   SOLVERS=ida,cvode,dopri5,rk4,zhai,genalpha,newmark TOLS=1e-3,1e-4,1e-5,1e-6,1e-7,1e-8 \
#   STEPS=1e-4,5e-5,2.5e-5,1.25e-5,6.25e-6,3.125e-6 REFERENCE=ida:1e-10 \
#   EXTRA="--set track.sleeper.count=120 --max-cpu 60" \
#   scripts/solver-study.sh cases/paper/sleeper-300-model1.toml 0.05 out/solver-study-fe
# The rigid-rail study: scripts/solver-study.sh (defaults).
set -euo pipefail
cd "$(dirname "$0")/.."
CASE=${1:-cases/examples/rigid-irr1-300-model4.toml}
T_END=${2:-0.1}
OUT=${3:-out/solver-study}
NAME=${4:-$(basename "$CASE" .toml)}
SOLVERS=${SOLVERS:-ida,cvode,dopri5,rk4,rosenbrock4,zhai,genalpha,newmark}
TOLS=${TOLS:-1e-3,1e-4,1e-5,1e-6,1e-7,1e-8,1e-9}
STEPS=${STEPS:-2e-4,1e-4,5e-5,2.5e-5,1.25e-5,6.25e-6}
REFERENCE=${REFERENCE:-ida:1e-11}
EXTRA=${EXTRA:-}
mkdir -p "$(dirname "$OUT")"
stdbuf -oL build/release/railflex compare "$CASE" --t-end "$T_END" --solvers "$SOLVERS" \
  --tolerances "$TOLS" --steps "$STEPS" --reference "$REFERENCE" \
  --channel w1l_normal_force --out "$OUT" $EXTRA | tee "$OUT.log"
cp "$OUT/compare.csv" "docs/figures/compare_${NAME}.csv"
TITLE="$NAME, w1l normal force, ${T_END} s, ref. $REFERENCE"
/usr/bin/python3 scripts/plot_compare.py "$OUT/compare.csv" "docs/figures/compare_${NAME}.png" \
  --title "$TITLE" --targets 1e-2,1e-4
/usr/bin/python3 scripts/plot_compare.py "$OUT/compare.csv" \
  "docs/figures/compare_${NAME}_dynamic.png" --error error_rms_dynamic \
  --title "$NAME, w1l normal force, ${T_END} s: error / dynamic RMS" --targets 1e-2,1e-4
