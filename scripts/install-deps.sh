#!/usr/bin/env bash
# Installs the Debian packages the build needs, only those that are missing, and says which
# and why before it starts.
# Usage: scripts/install-deps.sh [extra-package ...]
set -euo pipefail
packages=(cmake g++ make libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
          libmujoco-dev libqhull-dev libosmesa6-dev python3-dev pybind11-dev python3-pybind11 python3-numpy
          python3-pytest gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
          g++-aarch64-linux-gnu qemu-user "$@")
# What each package is for (printed for the missing ones).
why() {
  case $1 in
    cmake|make|g++) echo "the build" ;;
    libeigen3-dev) echo "the library's only dependency (Eigen 3.4, header-only)" ;;
    libgtest-dev|libgmock-dev) echo "the tests" ;;
    libbenchmark-dev) echo "the benchmarks" ;;
    liborocos-kdl-dev) echo "tests only: an independent kinematics cross-check (KDL)" ;;
    python3-matplotlib) echo "the figures (Debian's matplotlib brings a few dozen packages with it)" ;;
    libmujoco-dev|libqhull-dev|libosmesa6-dev) echo "the physics simulation (MuJoCo)" ;;
    clang) echo "the fuzz targets (libFuzzer)" ;;
    python3-dev) echo "the Python module arms_control: the interpreter's headers" ;;
    pybind11-dev|python3-pybind11) echo "the Python module arms_control: the C++/Python binding (pybind11 2.10)" ;;
    python3-numpy) echo "the Python module arms_control: arrays in and out" ;;
    python3-pytest) echo "the Python module's tests (run by CTest)" ;;
    gcc-arm-none-eabi) echo "the Cortex-M7 firmware example (bare-metal cross compiler)" ;;
    libstdc++-arm-none-eabi-newlib) echo "the Cortex-M7 firmware example (C++ headers and newlib for it)" ;;
    qemu-system-arm) echo "runs the Cortex-M7 example in CTest (the mps2-an500 board, semihosting)" ;;
    g++-aarch64-linux-gnu) echo "the 64-bit ARM cross build of the per-sample tests (scripts/test-aarch64.sh)" ;;
    qemu-user) echo "runs the 64-bit ARM tests (qemu-aarch64)" ;;
    *) echo "requested" ;;
  esac
}
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then exit 0; fi
echo "installing missing Debian packages (apt-get, without recommended extras):" >&2
for p in "${missing[@]}"; do printf '  %-20s %s\n' "$p" "$(why "$p")" >&2; done
if [[ $(id -u) -ne 0 ]]; then
  echo "error: not root; run: sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
echo "  apt-get update ..." >&2
apt-get update -qq
echo "  apt-get install ... (this can take a minute; the list of what it unpacks follows)" >&2
apt-get install -y -qq --no-install-recommends "${missing[@]}" | grep -E '^(Unpacking|Setting up) ' | sed 's/^/    /' >&2 || true
for p in "${missing[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || { echo "error: $p was not installed" >&2; exit 1; }
done
echo "  done" >&2
