#!/usr/bin/env bash
# The reference's completeness (docs/CMakeLists.txt runs it after Doxygen): Doxygen's warnings on
# the public headers (every public type, function and member documented, every comment well
# formed; zero is the rule), and every header of include/stickslip on a page of docs/api (a
# `doxygenfile` directive in one of the cpp_<layer>.md pages). Otherwise what is missing, and exit
# status 1.
# Usage: check_docs.sh DOXYGEN_WARNINGS_LOG SOURCE_DIR
set -euo pipefail
log=$1
src=$2
status=0
n=$(grep -c . "$log" || true)
if [ "$n" -ne 0 ]; then
  undocumented=$(grep -c "is not documented" "$log" || true)
  echo "check_docs: $n Doxygen warnings ($undocumented undocumented public entities) in the headers:" >&2
  head -20 "$log" >&2
  status=1
fi
missing=0
while IFS= read -r header; do
  rel=${header#"$src/include/"}
  group=${rel#stickslip/}
  group=${group%.hpp}
  group=${group//\//_}
  if ! grep -q "doxygengroup:: $group\$" "$src"/docs/api/cpp_*.md; then
    echo "check_docs: $rel is on no page of docs/api (add it to docs/api/cpp_$(basename "$(dirname "$rel")").md)" >&2
    missing=$((missing + 1))
  fi
done < <(find "$src/include/stickslip" -name '*.hpp' | sort)
[ "$missing" -eq 0 ] || status=1
[ "$status" -eq 0 ] && echo "check_docs: every public entity of include/stickslip documented and on a page, no Doxygen warning"
exit "$status"
