#!/usr/bin/env bash
# Installs every Debian 12 package railflex needs to build, test and plot.
# This is the one place that holds the package list; the README's quick-start
# commands and .ci/run call it. Packages already present are skipped.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config
  # numerics
  libeigen3-dev libsuitesparse-dev libsundials-dev libceres-dev
  libboost-dev libspectra-dev
  # I/O and CLI
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  # tests
  catch2
  # fuzzing (libFuzzer with clang 14: the fuzz preset, docs/fuzzing.md)
  clang-14 libfuzzer-14-dev
  # MPI sweeps (optional in CMake; built and tested when present: docs/sweep.md)
  libopenmpi-dev openmpi-bin
  # plots (Debian's python, not the one on PATH)
  python3-matplotlib python3-numpy
  # the railflex Python module and its tests (docs/library.md)
  python3-pybind11
  python3-dev
  python3-jsonschema
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
