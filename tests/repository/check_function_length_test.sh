#!/usr/bin/env bash
# scripts/check-function-length can fail: a 101-line function fails it (and is named), a
# 100-line one passes, and an allow-list entry lets the long one pass.
set -euo pipefail
script="$(cd "$(dirname "$0")/../.." && pwd)/scripts/check-function-length"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
mkdir "$dir/src"
# A function of n lines: the signature line, n - 2 statements (the last a return), the brace.
function_of() {
  echo "int $1() {"
  for ((i = 0; i < $2 - 3; ++i)); do echo "  int v$i = $i;"; done
  echo "  return 0;"
  echo "}"
}
{ function_of short 99; function_of exact 100; } >"$dir/src/ok.cpp"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$script" --allow /dev/null "$dir/src" >"$dir/out" 2>&1 || fail "100 lines failed: $(cat "$dir/out")"
function_of too_long 101 >"$dir/src/long.cpp"
if "$script" --allow /dev/null "$dir/src" >"$dir/out" 2>&1; then fail "101 lines passed"; fi
grep -q "long.cpp: too_long is 101 lines, over the limit of 100" "$dir/out" ||
  fail "message does not name the function: $(cat "$dir/out")"
grep -q "exact" "$dir/out" && fail "the 100-line function was reported: $(cat "$dir/out")"
echo "$dir/src/long.cpp too_long" >"$dir/allow"
"$script" --allow "$dir/allow" "$dir/src" >"$dir/out" 2>&1 || fail "allowed function failed"
echo "ok"
