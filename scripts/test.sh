#!/usr/bin/env bash
# Runs every test of the project (Rust, optimised with debug assertions and overflow checks on:
# the workspace's [profile.test]; every test binary runs even when one fails), checks that the API
# documentation builds without warnings, and ends with one summary line. Slow validation runs are
# #[ignore]d: scripts/test.sh -- --ignored
set -euo pipefail
cd "$(dirname "$0")/.."
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
cargo test --no-fail-fast --workspace --lib --bins --tests "$@" 2>&1 | tee "$log" || status=$?
# The API documentation builds without a warning (broken links, unescaped units).
docs=ok
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet || { docs=failed; status=1; }
echo "docs: $docs"
awk '/^test result:/ { for (i = 1; i <= NF; i++) { if ($(i+1) ~ /^passed/) p += $i; if ($(i+1) ~ /^failed/) f += $i } }
     END { printf "tests: %d passed, %d failed\n", p, f }' "$log"
exit "$status"
