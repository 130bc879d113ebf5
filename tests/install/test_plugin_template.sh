#!/usr/bin/env bash
# test_plugin_template.sh PREFIX TEMPLATE WORK CMAKE CXX [LAUNCHER]: the plugin template built
# outside servoflow's tree against the installed PREFIX only, its tests run, its graph run by the
# installed CLI with the template's plugin on SERVOFLOW_PLUGIN_PATH, then installed; the plugin
# also built with pkg-config alone, and built against an SDK of another ABI number (refused).
set -euo pipefail
prefix=$(readlink -f "$1") template=$(readlink -f "$2") work=$3 cmake=$4 cxx=$5 launcher=${6:-}
unset SERVOFLOW_PLUGIN_PATH SERVOFLOW_VIEW_DIR
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
args=(-S "$template" -B "$work/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$cxx"
      -DCMAKE_BUILD_TYPE=Release)
command -v ninja >/dev/null && args+=(-G Ninja)
if [ -n "$launcher" ]; then
  args+=(-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher")
  export CCACHE_BASEDIR="$template" CCACHE_NOHASHDIR=true
fi
"$cmake" "${args[@]}" >"$work/configure.log" 2>&1 || fail "configure: $(tail -20 "$work/configure.log")"
"$cmake" --build "$work/build" >"$work/build.log" 2>&1 || fail "build: $(tail -30 "$work/build.log")"
(cd "$work/build" && ctest --output-on-failure >"$work/ctest.log" 2>&1) || fail "its tests: $(tail -30 "$work/ctest.log")"

export SERVOFLOW_PLUGIN_PATH="$work/build/plugins"
sf=$prefix/bin/servoflow
"$sf" plugins mylib.lead_lag >"$work/plugins.txt"
grep -qF "zero_hz: number [Hz], default 5; > 0, finite" "$work/plugins.txt" || fail "plugins: $(cat "$work/plugins.txt")"
cd "$work"
"$sf" run "$template/graphs/motor_lead_lag.yaml" --domain 201 --no-progress --record rec 2>run.err ||
  fail "run: $(cat run.err)"
# The loop tracks: |reference - plant| stays within 20 mrad (a one-tick check of the wiring).
err=$(awk -F, 'FNR == 1 { next } FILENAME ~ /reference/ { r[$1] = $3; next } ($1 in r) {
                 e = $3 - r[$1]; if (e < 0) e = -e; if (e > m) m = e } END { printf "%.6f", m }' \
      rec/motor.reference.csv rec/motor.plant_state.csv)
awk -v e="$err" 'BEGIN { exit !(e > 0 && e < 0.02) }' || fail "tracking error $err rad"
"$cmake" --install "$work/build" --prefix "$work/installed" >/dev/null
[ -f "$work/installed/lib/servoflow/plugins/libservoflow_mylib.so" ] || fail "the plugin did not install"

# Without CMake: the installed pkg-config file is enough to build the plugin (plugin.hpp needs no
# define of servoflow's build), and the installed CLI lists the result.
pc_flags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags servoflow) || fail "pkg-config servoflow"
mkdir -p "$work/pc"
"$cxx" -O1 -fPIC -shared -fvisibility=hidden -Wl,--no-undefined -I"$template/include" $pc_flags \
  "$template/src/lead_lag.cpp" "$template/src/lowpass.cpp" -o "$work/pc/libservoflow_mylib.so" 2>"$work/pc.log" ||
  fail "pkg-config build: $(tail -20 "$work/pc.log")"
SERVOFLOW_PLUGIN_PATH="$work/pc" "$sf" plugins mylib >"$work/pc.txt" || fail "pkg-config plugin: $(cat "$work/pc.txt")"
grep -qF "$work/pc/libservoflow_mylib.so" "$work/pc.txt" && grep -qF "mylib.lowpass" "$work/pc.txt" ||
  fail "pkg-config plugin listing: $(cat "$work/pc.txt")"

# The same plugin built against an SDK of another ABI number (the installed headers, kAbiVersion
# bumped) is refused before any call, with both sides' versions.
abi=$(sed -n 's/^constexpr std::uint32_t kAbiVersion = \([0-9]*\);$/\1/p' "$prefix/include/servoflow/sdk/version.hpp")
[ -n "$abi" ] || fail "no kAbiVersion in the installed version.hpp"
sdk=$(sed -n 's/^#define SERVOFLOW_SDK_VERSION "\(.*\)"$/\1/p' "$prefix/include/servoflow/sdk/version.hpp")
mkdir -p "$work/other_abi/plugins" && cp -r "$prefix/include" "$work/other_abi/include"
sed -i "s/^constexpr std::uint32_t kAbiVersion = $abi;/constexpr std::uint32_t kAbiVersion = $((abi + 1));/; \
        s/^#define SERVOFLOW_SDK_VERSION \".*\"/#define SERVOFLOW_SDK_VERSION \"$sdk-other\"/" \
  "$work/other_abi/include/servoflow/sdk/version.hpp"
"$cxx" -O1 -fPIC -shared -fvisibility=hidden -I"$template/include" -I"$work/other_abi/include" \
  $(pkg-config --cflags eigen3) -std=c++17 "$template/src/lead_lag.cpp" "$template/src/lowpass.cpp" \
  -o "$work/other_abi/plugins/libservoflow_mylib.so" 2>"$work/other_abi.log" || fail "other-ABI build: $(cat "$work/other_abi.log")"
rc=0
SERVOFLOW_PLUGIN_PATH="$work/other_abi/plugins" "$sf" plugins mylib.lead_lag >"$work/other_abi.txt" 2>&1 || rc=$?
[ "$rc" -eq 1 ] || fail "a plugin of ABI $((abi + 1)) was not refused (exit $rc): $(cat "$work/other_abi.txt")"
want="'$work/other_abi/plugins/libservoflow_mylib.so' was built against servoflow SDK $sdk-other (plugin ABI $((abi + 1))); this runtime is SDK $sdk (ABI $abi): rebuild the plugin against this SDK"
grep -qxF "error: $want" "$work/other_abi.txt" || fail "other-ABI message: $(cat "$work/other_abi.txt")"
echo "ok: template built, tested and run against $prefix (max tracking error $err rad)"
