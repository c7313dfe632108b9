#!/usr/bin/env bash
# Main job: the paper's sleeper-excitation study (Models I and IV at 300 km/h on the FE
# track, out/sleeper/sleeper-300.png), preceded by the S1002 / 60E1 contact-geometry study.
# Installs missing Debian packages, builds the release preset, runs `railflex contact` for
# S1002 on 60E1 (1:40, gauge 1435, flange-back 1360, r0 0.46) with its plot
# (out/contact/s1002-60e1.png), then scripts/sleeper-study.sh. Usage: bash scripts/main-job.sh
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j"$(nproc)"

mkdir -p out/contact
./build/release/railflex contact \
  --wheel S1002 --rail 60E1 --inclination 0.025 --gauge 1.435 --flange-back 1.360 --r0 0.46 \
  --y-from -0.010 --y-to 0.010 --y-step 0.00025 --amplitude 0.003 \
  --out out/contact/s1002-60e1.csv | tee out/contact/s1002-60e1-summary.txt
./build/release/railflex conicity --dr-table out/contact/s1002-60e1.csv --amplitude 0.003 \
  | tee -a out/contact/s1002-60e1-summary.txt
/usr/bin/python3 scripts/plot_contact.py out/contact/s1002-60e1.csv out/contact/s1002-60e1.png \
  --title "S1002 on 60E1, 1:40, gauge 1435 mm, flange-back 1360 mm, r0 0.46 m"
echo "contact study: results in out/contact/ (s1002-60e1.csv, s1002-60e1.png, s1002-60e1-summary.txt)"

# The paper's sleeper-excitation study (Zhong et al. 2016 §3.1): Models I and IV at 300 km/h on the
# FE ballasted track, 0.7 s each (about 5-10 min per model on 2 cores) -> out/sleeper/sleeper-300.png
bash scripts/sleeper-study.sh
echo "main job: results in out/contact/ and out/sleeper/"
