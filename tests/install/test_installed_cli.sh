#!/usr/bin/env bash
# test_installed_cli.sh PREFIX BUILD WORK: the installed servoflow, run from an unrelated folder with
# no SERVOFLOW_* variables, uses only PREFIX: its library, plugins, graphs and view page.
set -euo pipefail
prefix=$(readlink -f "$1") build=$(readlink -f "$2") work=$3
unset SERVOFLOW_PLUGIN_PATH SERVOFLOW_VIEW_DIR
rm -rf "$work" && mkdir -p "$work" && cd "$work"
sf=$prefix/bin/servoflow
fail() { echo "FAIL: $*"; exit 1; }

"$sf" version >version.txt
grep -qxF "library:     $prefix/lib/libservoflow.so" version.txt || fail "library: $(cat version.txt)"
grep -qxF "plugin path: $prefix/lib/servoflow/plugins" version.txt || fail "plugin path: $(cat version.txt)"
grep -qxF "view page:   $prefix/share/servoflow/view" version.txt || fail "view: $(cat version.txt)"
for d in "$build/plugins" "$build/runtime" "$build/share"; do
  grep -qF "$d" version.txt && fail "the build tree's $d is on a path: $(cat version.txt)"
done
ldd "$sf" >ldd.txt
grep -qF "libservoflow.so => $prefix/bin/../lib/libservoflow.so" ldd.txt || fail "ldd: $(grep servoflow ldd.txt)"

"$sf" plugins >plugins.txt
[ "$(grep -c "^[a-z_]*  ($prefix/lib/servoflow/plugins/libservoflow_" plugins.txt)" -eq 12 ] || fail "plugins: $(cat plugins.txt)"
"$sf" plugins control.pid >pid.txt
grep -qF "anti_windup: choice, default clamp; one of: clamp | back_calculation | none" pid.txt ||
  fail "servoflow plugins control.pid: $(cat pid.txt)"

"$sf" run "$prefix/share/servoflow/graphs/examples/motor_pid.yaml" --duration 1 --domain 200 --no-progress \
  --record rec 2>run.err || fail "run: $(cat run.err)"
[ "$(ls rec/*.csv | wc -l)" -eq 6 ] || fail "recording: $(ls rec)"
grep -q "control.pid" rec/run.yaml || fail "run.yaml does not describe the graph"
for g in icasbot/parabola.yaml two_link/hybrid.yaml icasbot/calibrate.yaml; do
  "$sf" check "$prefix/share/servoflow/graphs/$g" >check.out 2>&1 || fail "check $g: $(cat check.out)"
done
# jog's default graph is the installed one (a dry run through driver.sim).
"$sf" jog --channel 0 --pwm 10 --for 0.05s --domain 200 >jog.out 2>&1 || fail "jog: $(cat jog.out)"
# Nothing is compiled in: a moved prefix finds its own files.
cp -a "$prefix" moved
moved/bin/servoflow version >moved.txt
grep -qxF "plugin path: $(readlink -f moved)/lib/servoflow/plugins" moved.txt || fail "moved prefix: $(cat moved.txt)"
moved/bin/servoflow check moved/share/servoflow/graphs/examples/motor_pid.yaml >/dev/null || fail "moved prefix: check"
rm -rf moved
echo "ok: the installed CLI ran motor_pid and checked the installed graphs from $work"
