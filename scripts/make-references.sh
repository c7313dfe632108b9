#!/usr/bin/env bash
# Regenerates the shipped reference solutions in cases/references/ (docs/reference-solutions.md,
# "Shipped references"): the paper's sleeper case (Models I and IV) and IRR-I case (Model IV),
# 0.1 s after a 0.2 s start, the tolerance ladder 1e-6 ... 1e-8 and the default discretisation
# ladders (rail elements per bay, the moving track window, the wheelset modes kept). Needs a release build (cmake --preset release && cmake --build
# --preset release). 10 (Model I) to 22 (Model IV) CPU min per case on one core.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/release/railflex
ref() {  # name case [options]
  local name=$1 case=$2
  shift 2
  "$bin" reference "$case" --t-end 0.3 --transient 0.2 --tolerances 1e-6,1e-7,1e-8 \
    --out "cases/references/$name" "$@"
}
case "${1:-all}" in
  sleeper-300-model1 | all) ref sleeper-300-model1 cases/paper/sleeper-300-model1.toml ;;&
  sleeper-300-model4 | all) ref sleeper-300-model4 cases/paper/sleeper-300-model4.toml ;;&
  irr1-300-model4 | all) ref irr1-300-model4 cases/paper/irr1-300-model4.toml ;;
  *) ;;
esac
sha256sum cases/references/*/reference.csv
