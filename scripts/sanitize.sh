#!/usr/bin/env bash
# Builds everything and runs the whole test suite (without the `heavy` label)
# under AddressSanitizer + UndefinedBehaviorSanitizer (--debug-cgal: the Debug
# build with CGAL's and Eigen's checks on, scripts/debug-checks.sh).
#
#   scripts/sanitize.sh                 # build-asan: RelWithDebInfo, -DCAGING_SANITIZE=address,undefined
#   scripts/sanitize.sh --debug-cgal    # = scripts/debug-checks.sh --all (Debug, CGAL checks on)
#   scripts/sanitize.sh [--debug-cgal] [extra ctest arguments, e.g. -R Loaders]
#
# Environment: BUILD_DIR (default build-asan), JOBS (default 2),
# CMAKE_EXTRA_ARGS, SANITIZERS (default address,undefined), CXX (default: the system c++; gcc
# defines __SANITIZE_ADDRESS__, which the suites use to scope leak checks).
# Any sanitizer report stops the test (halt_on_error) and fails it.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
JOBS="${JOBS:-2}"
# The Debug build with CGAL's checks is scripts/debug-checks.sh (kept here as an alias).
if [[ "${1:-}" == "--debug-cgal" ]]; then shift; exec "$ROOT/scripts/debug-checks.sh" --all "$@"; fi

CMAKE_ARGS=()
command -v ccache >/dev/null && CMAKE_ARGS+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
[[ -n "${CXX:-}" ]] && CMAKE_ARGS+=(-DCMAKE_CXX_COMPILER="$CXX")
# Extra configure arguments, e.g. CMAKE_EXTRA_ARGS="-DCAGING_BUILD_PLANNERS=OFF".
read -r -a EXTRA <<<"${CMAKE_EXTRA_ARGS:-}"
CMAKE_ARGS+=("${EXTRA[@]}")
BUILD_DIR="${BUILD_DIR:-$ROOT/build-asan}"
# The configuration is CMakePresets.json's "asan"; SANITIZERS overrides its sanitizers.
[[ -n "${SANITIZERS:-}" ]] && CMAKE_ARGS+=(-DCAGING_SANITIZE="$SANITIZERS")
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:print_stacktrace=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1}"
# Third-party reports we cannot fix are suppressed, each with its reason, in
# scripts/ubsan.supp and scripts/lsan.supp.
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1:suppressions=$ROOT/scripts/ubsan.supp}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-print_suppressions=0:suppressions=$ROOT/scripts/lsan.supp}"

echo "== configure $BUILD_DIR (asan)"
(cd "$ROOT" && cmake --preset asan -B "$BUILD_DIR" "${CMAKE_ARGS[@]}" >/dev/null)
echo "== build (-j$JOBS)"
cmake --build "$BUILD_DIR" -j"$JOBS"
echo "== ctest (excluding the heavy label)"
ctest --test-dir "$BUILD_DIR" -LE heavy --output-on-failure -j"$JOBS" --timeout "${TEST_TIMEOUT:-1500}" "$@"
echo "== asan: all tests passed"
