#!/usr/bin/env bash
# Runs every libFuzzer target for SECONDS each (CI: scripts/fuzz_all.sh 30), one
# after the other; builds them first (build-fuzz). Exits non-zero if any target
# found a crash, leak or timeout (the artifacts are in build-fuzz/artifacts/).
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SECONDS_EACH="${1:-30}"
BUILD_DIR="${BUILD_DIR:-$ROOT/build-fuzz}"
export BUILD_DIR
mapfile -t TARGETS < <("$ROOT/scripts/fuzz.sh" --list)

# Build once, then run each target without rebuilding.
"$ROOT/scripts/fuzz.sh" --build || { echo "fuzz build failed" >&2; exit 1; }

failed=()
for t in "${TARGETS[@]}"; do
  echo "=== fuzz_$t (${SECONDS_EACH}s)"
  FUZZ_NO_BUILD=1 "$ROOT/scripts/fuzz.sh" "$t" "$SECONDS_EACH" || failed+=("$t")
done
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz_all: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz_all: all ${#TARGETS[@]} targets ran ${SECONDS_EACH}s each without a crash, leak or timeout"
