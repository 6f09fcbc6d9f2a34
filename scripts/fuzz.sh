#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan, build dir build-fuzz) and runs one.
#
#   scripts/fuzz.sh TARGET SECONDS [extra libFuzzer flags...]
#   scripts/fuzz.sh --list       # the targets
#   scripts/fuzz.sh --build      # configure build-fuzz and build every target
#
# TARGET: polygon_json, polygon_holes, scene_json, off, obj, stl, placements_json, mjcf (or fuzz_<name>).
# The corpus grows in build-fuzz/corpus/TARGET; it is seeded from scenes/objects,
# tests/data/{good,bad,meshes}, tests/data/fuzz_regressions and fuzz/seeds/TARGET.
# Crashes, leaks and timeouts are written to build-fuzz/artifacts/TARGET/; the
# script then exits non-zero. Add the file under tests/data/fuzz_regressions/
# (test_fuzz_regressions loads every file there) once the bug is fixed.
# Environment: BUILD_DIR (default build-fuzz), CXX (default clang++-14 or clang++),
# JOBS (default 2), FUZZ_NO_BUILD=1 to skip the build, FUZZ_TIMEOUT (per input, s).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build-fuzz}"
JOBS="${JOBS:-2}"
TARGETS=(polygon_json polygon_holes scene_json off obj stl placements_json mjcf)

build() {
  if [[ -z "${CXX:-}" ]]; then
    if command -v clang++-14 >/dev/null; then CXX=clang++-14; else CXX=clang++; fi
  fi
  if [[ ! -f "$BUILD_DIR/CMakeCache.txt" ]]; then
    # RelWithDebInfo without NDEBUG: CGAL and Eigen assertions stay on while fuzzing.
    local launcher=()
    command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    # CMakePresets.json's "fuzz", with the clang found here.
    (cd "$ROOT" && cmake --preset fuzz -B "$BUILD_DIR" -DCMAKE_CXX_COMPILER="$CXX" "${launcher[@]}" >/dev/null)
  fi
  cmake --build "$BUILD_DIR" --target "$1" -j"$JOBS"
}

if [[ "${1:-}" == "--list" ]]; then printf '%s\n' "${TARGETS[@]}"; exit 0; fi
if [[ "${1:-}" == "--build" ]]; then build fuzz_all; exit 0; fi
if [[ $# -lt 2 ]]; then
  echo "usage: $0 TARGET SECONDS [libFuzzer flags...]   (targets: ${TARGETS[*]})" >&2
  exit 2
fi
TARGET="${1#fuzz_}"
SECONDS_TO_RUN="$2"
shift 2
if [[ ! " ${TARGETS[*]} " =~ " ${TARGET} " ]]; then
  echo "$0: unknown target '$TARGET' (targets: ${TARGETS[*]})" >&2
  exit 2
fi

if [[ -z "${FUZZ_NO_BUILD:-}" ]]; then build "fuzz_$TARGET"; fi
BIN="$BUILD_DIR/fuzz/fuzz_$TARGET"

# Seeds: the files of the repository that this parser reads (good and bad).
SEEDS="$BUILD_DIR/seeds/$TARGET"
CORPUS="$BUILD_DIR/corpus/$TARGET"
ARTIFACTS="$BUILD_DIR/artifacts/$TARGET"
rm -rf "$SEEDS"
mkdir -p "$SEEDS" "$CORPUS" "$ARTIFACTS"
case "$TARGET" in
  polygon_json|polygon_holes|scene_json) pattern='*.json' ;;
  off) pattern='*.off' ;;
  obj) pattern='*.obj' ;;
  stl) pattern='*.stl' ;;
  placements_json|mjcf) pattern='' ;;
esac
if [[ -n "$pattern" ]]; then
  for dir in "$ROOT/scenes/objects" "$ROOT/tests/data/good" "$ROOT/tests/data/bad" "$ROOT/tests/data/meshes" \
             "$ROOT/tests/data/fuzz_regressions"; do
    [[ -d "$dir" ]] || continue
    find "$dir" -maxdepth 1 -type f -name "$pattern" -size -64k -exec cp -t "$SEEDS" {} +
  done
fi
if [[ -d "$ROOT/fuzz/seeds/$TARGET" ]]; then cp "$ROOT/fuzz/seeds/$TARGET"/* "$SEEDS"/; fi
if [[ "$TARGET" == placements_json && -d "$ROOT/tests/data/fuzz_regressions/placements" ]]; then
  find "$ROOT/tests/data/fuzz_regressions/placements" -type f -exec cp -t "$SEEDS" {} +
fi

FLAGS=(-max_total_time="$SECONDS_TO_RUN" -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048
       -max_len=8192 -print_final_stats=1 -artifact_prefix="$ARTIFACTS/")
DICT="$ROOT/fuzz/dict/$TARGET.dict"
[[ -f "$DICT" ]] && FLAGS+=(-dict="$DICT")

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:abort_on_error=1:print_stacktrace=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
LOG="$BUILD_DIR/fuzz_$TARGET.log"
echo "fuzz_$TARGET: ${SECONDS_TO_RUN}s, corpus $CORPUS ($(ls "$CORPUS" | wc -l) files) + seeds $SEEDS ($(ls "$SEEDS" | wc -l) files); log $LOG"
set +e
"$BIN" "${FLAGS[@]}" "$@" "$CORPUS" "$SEEDS" >"$LOG" 2>&1
status=$?
set -e
# libFuzzer's final line and stats: executions, coverage (cov: edges, ft: features).
grep -E '^#[0-9]+[[:space:]]+(INITED|DONE)|^stat::|^Done [0-9]+ runs' "$LOG" || true
if [[ $status -ne 0 ]]; then
  echo "fuzz_$TARGET: FAILED (exit $status); the report:" >&2
  grep -E 'ERROR:|SUMMARY:|runtime error|terminate|invariant|Test unit written|artifact_prefix|Deadly signal|Timeout|out-of-memory|^Expr:|^File:|^Line:' "$LOG" | head -24 >&2
  # The frames of our code (a CI log is all there is of a crash on a fresh machine).
  grep -E '^ +#[0-9]+ 0x[0-9a-f]+ in .* /[^ ]*/(caging|importers|fuzz|apps)/[^ ]+:[0-9]+' "$LOG" | sed -E 's/ \(BuildId: [0-9a-f]+\)//' | head -12 >&2
  ls -1 "$ARTIFACTS" >&2
  # Small inputs in full, to reproduce from the log: base64 -d > input; $BIN input
  for artifact in "$ARTIFACTS"/*; do
    [[ -f "$artifact" && $(stat -c %s "$artifact") -le 4096 ]] || continue
    echo "fuzz_$TARGET: $(basename "$artifact") as base64:" >&2
    base64 -w 100 "$artifact" >&2
  done
  exit 1
fi
echo "fuzz_$TARGET: OK, no crash, leak or timeout; corpus now $(ls "$CORPUS" | wc -l) files"
