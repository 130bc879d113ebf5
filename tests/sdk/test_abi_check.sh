#!/usr/bin/env bash
# The ABI checker on a copy of the SDK headers: a comment or whitespace change passes, a code
# change without a kAbiVersion bump fails and says to bump, a bump without a new record fails and
# says to update it, and the update makes it pass again.
#   test_abi_check.sh CMAKE SCRIPT SDK_DIR CXX
set -euo pipefail
cmake=$1 script=$2 sdk=$3 cxx=$4
tmp=$(mktemp -d "${TMPDIR:-/tmp}/sdk_abi.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cp -r "$sdk" "$tmp/sdk"
rm -f "$tmp/sdk/abi.txt"
run() { "$cmake" -DSDK_DIR="$tmp/sdk" -DRECORD="$tmp/abi.txt" -DCXX="$cxx" "$@" -P "$script" >"$tmp/out" 2>&1; }
fail() { echo "FAIL: $*"; cat "$tmp/out"; exit 1; }
expect_ok() { run "$@" || fail "expected success"; }
expect_error() {  # TEXT
  if run; then fail "expected an error containing '$1'"; fi
  grep -qF "$1" "$tmp/out" || fail "the error does not say '$1'"
}

expect_error "no SDK ABI record"
expect_ok -DMODE=update
expect_ok

# Comments and whitespace are not the ABI.
printf '\n// a new comment\n/* and a block\n   comment */\n' >>"$tmp/sdk/block.hpp"
sed -i 's/^namespace servoflow {$/namespace   servoflow   {  \/\/ reformatted/' "$tmp/sdk/ports.hpp"
expect_ok

# A changed struct is.
sed -i 's/  int aux_size = 0;/  int aux_size = 0;\n  int added_field = 0;/' "$tmp/sdk/ports.hpp"
grep -q added_field "$tmp/sdk/ports.hpp" || fail "the test could not edit ports.hpp"
abi=$(sed -n 's/^constexpr std::uint32_t kAbiVersion = \([0-9]*\);$/\1/p' "$tmp/sdk/version.hpp.in")
[ -n "$abi" ] || fail "no kAbiVersion in version.hpp.in"
next=$((abi + 1))
expect_error "Bump kAbiVersion"
expect_error "still $abi"

# Bumped but not recorded, then recorded.
sed -i "s/kAbiVersion = $abi;/kAbiVersion = $next;/" "$tmp/sdk/version.hpp.in"
expect_error "kAbiVersion is $next but"
expect_ok -DMODE=update
grep -q "^abi $next sha256 [0-9a-f]\{64\}$" "$tmp/abi.txt" || fail "record: $(cat "$tmp/abi.txt")"
expect_ok
echo "ok: comment passes, code change without a bump fails, bump + update passes"
