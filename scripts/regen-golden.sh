#!/bin/sh
# Regenerates the golden results tests/golden/*.json from the current code.
# Run it only after a change that is meant to move the numbers, then review
# `git diff tests/golden` (see tests/golden/README.md).
# Usage: scripts/regen-golden.sh [BUILD_DIR]   (default: build)
set -eu
cd "$(dirname "$0")/.."
build=${1:-build}
cmake --build "$build" --target test_golden test_golden_robust
CAGING_REGENERATE_GOLDEN=1 "$build/bin/test_golden" --gtest_filter='CanonicalObjects/*'
CAGING_REGENERATE_GOLDEN=1 "$build/bin/test_golden_robust"
git status --short tests/golden
