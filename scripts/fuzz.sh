#!/usr/bin/env bash
# Builds the libFuzzer targets (the `fuzz` preset: clang 14, ASan + UBSan) and runs each for a
# fixed number of executions on a corpus seeded from cases/ (docs/fuzzing.md).
#   bash scripts/fuzz.sh [RUNS] [TARGET...]      RUNS default 10000; all targets by default
# A crash stops with a non-zero exit; its input is kept as build/fuzz/crash-<target>-*.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-10000}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_case_toml fuzz_profile fuzz_modal_json fuzz_measured_csv
  fuzz_irregularity_csv fuzz_dr_table)

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"

seeds=build/fuzz/seeds
mkdir -p "$seeds"/{fuzz_case_toml,fuzz_profile,fuzz_modal_json,fuzz_measured_csv,fuzz_irregularity_csv,fuzz_dr_table}
# Case and preset TOML files, one of them with --set lines after "#--set".
for f in cases/*/*.toml; do cp "$f" "$seeds/fuzz_case_toml/$(echo "$f" | tr / _)"; done
{ cat cases/examples/rigid-irr1-300-model4.toml; printf '#--set\nrun.speed=50\nwheelset.modes[0]=2\n'; } \
  >"$seeds/fuzz_case_toml/with-set.toml"
# Profiles: the first byte picks the reader (even: SIMPACK, odd: two columns).
for f in cases/profiles/*.prw cases/profiles/*.prr; do
  { printf 'T'; cat "$f"; } >"$seeds/fuzz_profile/simpack-$(basename "$f")"  # 'T' = 0x54: even
done
for f in cases/profiles/*.txt; do
  { printf 'S'; cat "$f"; } >"$seeds/fuzz_profile/two-column-$(basename "$f")"  # 'S' = 0x53: odd
done
# Modal JSON: written by `railflex modes` when the release build is there, else a minimal one.
if [ -x build/release/railflex ]; then
  build/release/railflex modes --wheelset cases/wheelsets/crh380a.toml --fmax 300 \
    --out "$seeds/fuzz_modal_json/crh380a.json" >/dev/null 2>&1 || true
fi
printf '%s\n' '{"interface_nodes": {"contact_left": [0, -0.75, 0.43], "contact_right": [0, 0.75, 0.43], "bearing_left": [0, -1, 0], "bearing_right": [0, 1, 0]}, "modes": [{"frequency_hz": 100, "damping_ratio": 0.01, "harmonic": 1, "kind": "bending", "plane": "vertical", "rim_left": [0, 0, 1, 0, 0, 0], "rim_right": [0, 0, 1, 0, 0, 0], "bearing_left": [0, 0, 1], "bearing_right": [0, 0, 1]}]}' \
  >"$seeds/fuzz_modal_json/minimal.json"
# Measured records and irregularity CSVs.
printf 't,ab1l_acc_z [m/s^2],w1l_normal_force\n0,0.1,70000\n0.001,0.2,70100\n0.002,-0.1,69900\n' \
  >"$seeds/fuzz_measured_csv/record.csv"
cp cases/irregularities/example-measured.csv "$seeds/fuzz_irregularity_csv/"
# Δr tables (the EN 15302 benchmark tables).
cp tests/data/en15302/*_dr.txt "$seeds/fuzz_dr_table/" 2>/dev/null || true
printf '# y dr\n-0.01 -0.0004\n-0.005 -0.0002\n0 0\n0.005 0.0002\n0.01 0.0004\n' \
  >"$seeds/fuzz_dr_table/linear.txt"

status=0
for t in "${targets[@]}"; do
  corpus=build/fuzz/corpus/$t
  mkdir -p "$corpus"
  log=build/fuzz/$t.log
  if ! build/fuzz/fuzz/$t -runs="$runs" -max_len=8192 -timeout=30 -rss_limit_mb=4096 \
      -artifact_prefix="build/fuzz/crash-$t-" "$corpus" "$seeds/$t" >"$log" 2>&1; then
    echo "fuzz: $t FAILED (see $log)" >&2
    status=1
  fi
  done_line=$(grep -E "^#[0-9]+\s+DONE" "$log" | tail -1 || true)
  echo "fuzz: $t: ${done_line:-no DONE line} (log $log)"
done
exit $status
