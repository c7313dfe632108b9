#!/usr/bin/env bash
# Sleeper-excitation study (Zhong et al. 2016 §3.1): Models I and IV at 300 km/h on the FE
# track, then the first wheel's forces and spectra with V/0.6 and the bending frequencies
# marked (out/sleeper/sleeper-300.png). Needs a built release preset (scripts/main-job.sh).
# Usage: bash scripts/sleeper-study.sh
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p out/sleeper
for m in 1 4; do
  ./build/release/railflex run cases/paper/sleeper-300-model$m.toml --out out/sleeper/model$m \
    | tee out/sleeper/model$m-summary.txt
done
# Bending frequencies of the CRH380A wheelset of cases/wheelsets/crh380a.toml (its header).
/usr/bin/python3 scripts/plot_run.py out/sleeper/sleeper-300.png out/sleeper/model1 out/sleeper/model4 \
  --labels "Model I (rigid),Model IV (flexible)" --spacing 0.6 --bending 115.2,208.6,342.4 \
  --title "Sleeper excitation, 300 km/h: first wheel forces (Models I and IV)"
echo "sleeper study: results in out/sleeper/"
