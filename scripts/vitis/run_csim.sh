#!/bin/sh
# C simulation of the tops in this hand-off package with the host compiler, compiled as the vendor's
# csim_design compiles them by default (C++14, unoptimised -O0, the top and its testbench, nothing
# else). Part of the package made by `cmake --build build --target hls-package`; run it from anywhere:
#   sh run_csim.sh                 every top of hls/tops/shipped_tops.txt
#   sh run_csim.sh TOP [TOP ...]   the named tops
# Environment: CXX (default c++), LMHLS_CSIM_STD (default c++14), LMHLS_CSIM_BUILD (default ./csim_build).
# Exit 0 only if every testbench compiled and passed.
set -u
here=$(cd "$(dirname "$0")" && pwd)
cxx=${CXX:-c++}
std=${LMHLS_CSIM_STD:-c++14}
out=${LMHLS_CSIM_BUILD:-$here/csim_build}
mkdir -p "$out" || exit 1
if [ $# -gt 0 ]; then
  tops="$*"
else
  tops=$(sed -e 's/#.*//' "$here/hls/tops/shipped_tops.txt" | awk 'NF { print $1 }')
fi
fail=0
for top in $tops; do
  if ! "$cxx" -std="$std" -O0 -Wno-unknown-pragmas -I"$here" "$here/testbench/handoff/tb_$top.cpp" \
       "$here/hls/tops/$top.cpp" -o "$out/tb_$top"; then
    echo "$top: FAILED to compile (-std=$std)"
    fail=1
    continue
  fi
  "$out/tb_$top" "$here/data/golden/$top" || fail=1
done
[ $fail -eq 0 ] && echo "run_csim: PASSED: $tops" || echo "run_csim: FAILED"
exit $fail
