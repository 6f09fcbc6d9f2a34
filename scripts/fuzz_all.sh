#!/usr/bin/env bash
# Runs every libFuzzer target for SECONDS each (CI: scripts/fuzz_all.sh 30), two
# at a time; builds them first (build-fuzz). Exits non-zero if any target
# found a crash, leak or timeout (the artifacts are in build-fuzz/artifacts/).
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SECONDS_EACH="${1:-30}"
BUILD_DIR="${BUILD_DIR:-$ROOT/build-fuzz}"
export BUILD_DIR
mapfile -t TARGETS < <("$ROOT/scripts/fuzz.sh" --list)

# Build once, then run each target without rebuilding.
build_start=$(date +%s)
"$ROOT/scripts/fuzz.sh" --build || { echo "fuzz build failed" >&2; exit 1; }
echo "fuzz_all: fuzz build took $(( $(date +%s) - build_start )) s"

# Two targets at a time (FUZZ_PARALLEL): each libFuzzer process uses one core.
PARALLEL="${FUZZ_PARALLEL:-2}"
failed=()
for ((i = 0; i < ${#TARGETS[@]}; i += PARALLEL)); do
  batch=("${TARGETS[@]:i:PARALLEL}")
  pids=()
  for t in "${batch[@]}"; do
    FUZZ_NO_BUILD=1 "$ROOT/scripts/fuzz.sh" "$t" "$SECONDS_EACH" >"$BUILD_DIR/fuzz_all_$t.out" 2>&1 &
    pids+=($!)
  done
  for k in "${!batch[@]}"; do
    t=${batch[k]}
    wait "${pids[k]}" || failed+=("$t")
    echo "=== fuzz_$t (${SECONDS_EACH}s)"
    cat "$BUILD_DIR/fuzz_all_$t.out"
  done
done
# The last line is the plain "N passed, N failed" count (one per target).
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz_all: FAILED: ${failed[*]} (artifacts in $BUILD_DIR/artifacts/)" >&2
  echo "fuzz: $(( ${#TARGETS[@]} - ${#failed[@]} )) passed, ${#failed[@]} failed"
  exit 1
fi
echo "fuzz_all: all ${#TARGETS[@]} targets ran ${SECONDS_EACH}s each without a crash, leak or timeout"
echo "fuzz: ${#TARGETS[@]} passed, 0 failed"
