#!/usr/bin/env bash
# Builds the toolkit with every library check on and runs the test suite
# (without the `heavy` label):
#   - no NDEBUG, hence no CGAL_NDEBUG: CGAL's preconditions, assertions and
#     postconditions are checked (a failure throws CGAL::Failure_exception,
#     which fails the test); Eigen's eigen_assert (sizes, indices) is on;
#   - _GLIBCXX_ASSERTIONS: bounds checks in std::vector, std::array, std::string ...;
#   - with --expensive, also CGAL_CHECK_EXPENSIVE (validity checks after each
#     operation; much slower).
# Optimised at -O1 so that the suite runs in minutes (the checks are the point,
# not the debugger); DEBUG_FLAGS="-O0 -g" for a debuggable build.
#
#   scripts/debug-checks.sh                  # build-debug, then ctest -LE heavy
#   scripts/debug-checks.sh --expensive      # the same with CGAL_CHECK_EXPENSIVE (build-debug-expensive)
#   scripts/debug-checks.sh --all            # also planners/, validation/, reports/ (no CGAL there)
#   scripts/debug-checks.sh [...] -R Loaders # extra ctest arguments
#
# By default only the core library, the CLI (cages, query, simplify) and their
# tests are built: CGAL is used in caging/ only, so that is where its checks
# can fire; the CLI tests of the planner and physics subcommands are skipped.
# Environment: BUILD_DIR, JOBS (default 2), DEBUG_FLAGS (default -O1), CMAKE_EXTRA_ARGS.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
JOBS="${JOBS:-2}"
EXPENSIVE=0
ALL=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --expensive) EXPENSIVE=1; shift ;;
    --all) ALL=1; shift ;;
    *) break ;;
  esac
done

DEFINES="-D_GLIBCXX_ASSERTIONS"
if [[ $EXPENSIVE == 1 ]]; then
  DEFINES+=" -DCGAL_CHECK_EXPENSIVE"
  BUILD_DIR="${BUILD_DIR:-$ROOT/build-debug-expensive}"
else
  BUILD_DIR="${BUILD_DIR:-$ROOT/build-debug}"
fi
# The configuration is CMakePresets.json's "debug-checks" (core only: the CLI
# tests of the subcommands absent from it skip themselves), with --all its
# modules on; DEBUG_FLAGS replaces the -O1.
PRESET=debug-checks
CMAKE_ARGS=("-DCMAKE_CXX_FLAGS_DEBUG=${DEBUG_FLAGS:--O1} $DEFINES")
command -v ccache >/dev/null && CMAKE_ARGS+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
if [[ $ALL == 1 ]]; then
  CMAKE_ARGS+=(-DCAGING_BUILD_PLANNERS=ON -DCAGING_BUILD_VALIDATION=ON -DCAGING_BUILD_REPORTS=ON)
fi
read -r -a EXTRA <<<"${CMAKE_EXTRA_ARGS:-}"
CMAKE_ARGS+=("${EXTRA[@]}")

start=$(date +%s)
echo "== configure $BUILD_DIR (Debug, $DEFINES, ${DEBUG_FLAGS:--O1})"
(cd "$ROOT" && cmake --preset "$PRESET" -B "$BUILD_DIR" "${CMAKE_ARGS[@]}" >/dev/null)
echo "== build (-j$JOBS)"
cmake --build "$BUILD_DIR" -j"$JOBS"
built=$(date +%s)
echo "== ctest (excluding the heavy label)"
ctest --test-dir "$BUILD_DIR" -LE heavy --output-on-failure -j"$JOBS" --timeout "${TEST_TIMEOUT:-1500}" "$@"
end=$(date +%s)
echo "== debug checks: all tests passed (build $((built - start)) s, tests $((end - built)) s)"
