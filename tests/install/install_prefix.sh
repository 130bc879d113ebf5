#!/usr/bin/env bash
# install_prefix.sh CMAKE BUILD PREFIX: a fresh `cmake --install BUILD --prefix PREFIX` (stripped).
set -euo pipefail
cmake=$1 build=$2 prefix=$3
rm -rf "$prefix"
"$cmake" --install "$build" --prefix "$prefix" --strip >/dev/null
for f in bin/servoflow lib/libservoflow.so lib/libservoflow_board_link.so lib/servoflow/libservoflow_testing.a \
         lib/cmake/servoflow/servoflowConfig.cmake lib/cmake/servoflow/servoflowConfigVersion.cmake \
         lib/cmake/servoflow/ServoflowPlugin.cmake lib/pkgconfig/servoflow.pc include/servoflow/sdk.hpp \
         include/servoflow/sdk/version.hpp include/servoflow/testing/block_harness.hpp \
         include/servoflow/components/control/pid.hpp share/servoflow/graphs/icasbot/robot.yaml \
         share/servoflow/view/index.html share/servoflow/view/uPlot.iife.min.js; do
  [ -e "$prefix/$f" ] || { echo "FAIL: $prefix/$f was not installed"; exit 1; }
done
n=$(ls "$prefix"/lib/servoflow/plugins/libservoflow_*.so | wc -l)
[ "$n" -eq 12 ] || { echo "FAIL: $n plugin libraries installed, expected the 12 families"; exit 1; }
for t in test stray; do
  [ ! -e "$prefix/lib/servoflow/plugins/libservoflow_$t.so" ] || { echo "FAIL: the test plugin $t was installed"; exit 1; }
done
echo "ok: installed into $prefix"
