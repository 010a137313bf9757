#!/usr/bin/env bash
# scripts/fetch-data.sh --verify on a scratch folder: a missing file is listed with how to get it
# (exit 0, exit 1 with --strict), a changed file fails, an intact one passes; no network needed.
set -u
here=$(cd "$(dirname "$0")/../.." && pwd)
work=${OMNILRF_TEST_TMP:-/tmp}/fetch_data_test
rm -rf "$work"; mkdir -p "$work/relations"
script=$here/scripts/fetch-data.sh
fail() { echo "fetch_data_test: $*"; exit 1; }

out=$("$script" --verify "$work") || fail "an empty folder must verify (missing is not changed): $out"
echo "$out" | grep -q "missing: relations/intel.relations (no public download" || fail "missing file not named: $out"
echo "$out" | grep -q "missing: people/demo_stationary_simple_environment/demo_stationary_simple_environment.bag (scripts/fetch-data.sh" \
  || fail "the fetch command is not named: $out"
"$script" --verify --strict "$work" >/dev/null && fail "--strict must fail on missing files"

echo "not the relations" > "$work/relations/intel.relations"
out=$("$script" --verify "$work") && fail "a changed file must fail"
echo "$out" | grep -q "CHANGED: relations/intel.relations" || fail "changed file not named: $out"

"$script" --verify "$work/absent" 2>/dev/null; [ $? -eq 2 ] || fail "an absent folder must be exit 2"
"$script" --list | grep -q "carmen/intel-corrected.log.gz" || fail "--list lacks a file"
echo "fetch_data_test: ok"
