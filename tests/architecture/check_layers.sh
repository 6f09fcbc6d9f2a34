#!/usr/bin/env bash
# The core's folders are layers, in the order data flows through them: a file
# may include the core's headers of its own folder and of the folders before
# it, never of a later one (ARCHITECTURE.md). Every file obeying this for its
# direct includes makes it hold for everything a file reaches.
# Usage: check_layers.sh SOURCE_DIR
set -euo pipefail
root=$1
layers=(support geometry decomposition solvers roadmaps bounds io run)
status=0
checked=0
for ((i = 0; i < ${#layers[@]}; i++)); do
  layer=${layers[i]}
  later=("${layers[@]:i+1}")
  files=$(find "$root/caging/src/$layer" "$root/caging/include/caging/$layer" -type f \( -name '*.cpp' -o -name '*.h' \) \
            2>/dev/null | sort)
  [ -n "$files" ] || { echo "layers: no files in caging/*/$layer"; status=1; continue; }
  for f in $files; do
    checked=$((checked + 1))
    [ ${#later[@]} -gt 0 ] || continue
    pattern="^#include \"(caging/)?($(IFS='|'; echo "${later[*]}"))/"
    if bad=$(grep -nE "$pattern" "$f"); then
      while IFS= read -r line; do
        echo "layers: ${f#"$root"/}:${line%%:*} ($layer) includes a later layer: ${line#*:}"
      done <<<"$bad"
      status=1
    fi
  done
done
# Nothing outside the core's folders: every source and header lives in a layer.
stray=$(find "$root/caging/src" "$root/caging/include/caging" -maxdepth 1 -type f \( -name '*.cpp' -o -name '*.h' \))
if [ -n "$stray" ]; then
  echo "layers: files outside a layer folder: $stray"
  status=1
fi
echo "layers: $checked files of the core checked against the order ${layers[*]}"
exit $status
