#!/usr/bin/env bash
# Installs the Debian packages ascentopt needs, only those missing; extra
# package names on the command line are installed the same way
# (scripts/fuzz.sh adds clang's). chromium: the browser test of the HTML report;
# libpng-dev: that test reads its screenshot; OpenMPI: studies across machines
# (mpirun -n N ascentopt study).
set -euo pipefail
packages=(cmake ninja-build g++ pkg-config libeigen3-dev libyaml-cpp-dev coinor-libipopt-dev libnlopt-cxx-dev
          libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev libfmt-dev gnuplot-nox python3
          libpng-dev chromium libopenmpi-dev openmpi-bin "$@")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
