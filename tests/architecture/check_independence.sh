#!/usr/bin/env bash
# The OMPL checker (planners/) and the physics validation (validation/) must
# never reach the roadmap code they check: no source of theirs may include,
# even through other headers, a decomposition, cell complex or roadmap
# header. The compiler lists each file's headers (-MM -MG: missing
# third-party headers are only named, not needed).
# Usage: check_independence.sh CXX SOURCE_DIR
set -euo pipefail
cxx=$1
root=$2
# The core's decomposition/, roadmaps/ and run/ folders, and the io headers
# that carry roadmap types.
forbidden='caging/(decomposition|roadmaps|run)/[a-z_0-9]+\.h|caging/io/(scene|result_json)\.h'
status=0
checked=0
for f in "$root"/planners/src/*.cpp "$root"/planners/include/caging/planners/*.h \
         "$root"/validation/src/*.cpp "$root"/validation/include/caging/validation/*.h; do
  deps=$("$cxx" -std=c++20 -x c++ -MM -MG -I"$root/caging/include" -I"$root/planners/include" \
           -I"$root/validation/include" "$f")
  if bad=$(grep -oE "$forbidden" <<<"$deps" | sort -u | tr '\n' ' ') && [ -n "$bad" ]; then
    echo "independence: ${f#"$root"/} reaches $bad"
    status=1
  fi
  checked=$((checked + 1))
done
echo "independence: $checked files of planners/ and validation/ checked"
exit $status
