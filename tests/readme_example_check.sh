#!/usr/bin/env bash
# readme_example_check.sh README.md EXAMPLE.cpp: passes when README.md quotes
# EXAMPLE.cpp, from its first #include to its end, as one ```cpp block, so
# the example a reader copies is the one the consumer test builds and runs.
set -euo pipefail
readme=$1 example=$2
expected=$(sed -n '/^#include/,$p' "$example")
first=$(head -n 1 <<<"$expected")
quoted=$(awk -v first="$first" '
  /^```cpp$/ { inside = 1; n = 0; buf = ""; next }
  inside && /^```$/ { if (found) { printf "%s", buf; exit } inside = 0; next }
  inside { if (n++ == 0 && $0 == first) found = 1; buf = buf $0 "\n" }' "$readme")
if [[ -z $quoted ]]; then
  echo "$readme has no \`\`\`cpp block starting with '$first' (the quote of $example)" >&2
  exit 1
fi
if [[ $quoted != "$expected" ]]; then
  echo "$readme's quote of $example differs from the file:" >&2
  diff <(echo "$quoted") <(echo "$expected") >&2 || true
  exit 1
fi
echo "README quotes $(basename "$example") exactly"
