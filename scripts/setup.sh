#!/usr/bin/env bash
# Installs what lmhls needs from Debian packages, skipping what is already there.
# Idempotent; run as root on Debian 12 (bookworm) or later.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libopencv-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libsuitesparse-dev
  python3 python3-numpy python3-matplotlib
  libsqlite3-dev colmap
  python3-dev python3-pip ccache  # the Python module: headers, pip; ccache shares host objects
  clang libfuzzer-14-dev libclang-rt-14-dev   # sanitizer build and libFuzzer harnesses
)
# tclsh: ctest runs the generated Vitis Tcl scripts against stub commands (handoff_tcl_dryrun).
packages+=(tcl)
# lld: the build links with it when present (cmake/lmhls_build_flags.cmake), 4-15x faster than ld.bfd here.
packages+=(lld)
# The Xilinx Runtime's headers and libraries: the device layer's XRT backend (--backend xrt) is built when
# they are found. Without a board it reports which part of the runtime is missing.
packages+=(libxrt-dev)
# Ceres is optional: only the comparison benchmark uses it.
if [ "${LMHLS_WITH_CERES:-1}" = "1" ]; then packages+=(libceres-dev); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
else
  echo "setup: all packages present" >&2
fi

# Python module and its tests: pip packages for python3.
"$(dirname "$0")/setup_python.sh"
