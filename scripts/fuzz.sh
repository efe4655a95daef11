#!/usr/bin/env bash
# Fuzzes the scene loaders briefly: builds fuzz/ (gltf_fuzz, obj_fuzz) with
# clang++-14, libFuzzer, AddressSanitizer and UBSan; runs each target once
# over its committed regression inputs (fuzz/regressions/<target>/); then
# fuzzes both side by side, one core each, for TESSERA_FUZZ_SECONDS
# (default 45) from seeds copied out of tests/assets and fuzz/seeds. Exits
# non-zero on a crash, leak, timeout or out-of-memory, printing the
# reproducer's path and libFuzzer's report. .ci/run calls it. The build
# and its corpora live in TESSERA_FUZZ_BUILD (default build/fuzz), and the
# corpora grow from one run to the next there.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

# clang-14 and libclang-rt-14-dev are in install-deps.sh's list; llvm-14
# brings llvm-symbolizer, without which the stacks have no file and line
# (install-deps.sh installs no recommended packages, and clang-14 only
# recommends it).
bash scripts/install-deps.sh llvm-14

build=${TESSERA_FUZZ_BUILD:-build/fuzz}
seconds=${TESSERA_FUZZ_SECONDS:-45}
targets=(gltf obj)
# Per input: 10 s, then a hang is reported. 2 GiB resident (and per
# allocation) covers every legitimate input at the loaders' limits within
# the seed sizes; more is an out-of-memory finding.
limits=(-rss_limit_mb=2048 -timeout=10)

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
if [[ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]]; then
  export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
fi

cmake -S fuzz -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14
cmake --build "$build" -j2

# Seeds, fresh from the test assets every run (they are not committed
# twice): the binary and embedded glTF models up to 64 KiB (bigger ones
# slow every mutation and add little), and each OBJ with its first MTL
# library appended after obj_fuzz's marker, its mtllib renamed to the
# fuzz.mtl the target writes and its texture maps to the target's fuzz.png
# (a missing texture would end every load at the first material).
seeds=$build/seeds
rm -rf "$seeds"
mkdir -p "$seeds/gltf" "$seeds/obj"
while IFS= read -r -d '' file; do
  cp "$file" "$seeds/gltf/$(echo "${file#tests/assets/gltf/}" | tr '/' '_')"
done < <(find tests/assets/gltf \( -name '*.glb' -o -path '*/glTF-Embedded/*.gltf' \) -type f -size -65k -print0 \
  2>/dev/null || true)
while IFS= read -r -d '' file; do
  seed="$seeds/obj/$(echo "${file#tests/assets/obj/}" | tr '/' '_')"
  mtl=$(sed -n 's/^[[:space:]]*mtllib[[:space:]]\{1,\}\([^[:space:]]*\).*/\1/p' "$file" | head -n 1)
  if [[ -n "$mtl" && -f "$(dirname "$file")/$mtl" ]]; then
    { sed 's/^[[:space:]]*mtllib[[:space:]].*/mtllib fuzz.mtl/' "$file"
      printf '\n#tessera-fuzz-mtl\n'
      sed -E 's/^([[:space:]]*(map_[A-Za-z]+|bump|norm|disp|decal|refl)[[:space:]](.*[[:space:]])?)[^[:space:]]+[[:space:]]*$/\1fuzz.png/' \
        "$(dirname "$file")/$mtl"; } > "$seed"
  else
    cp "$file" "$seed"
  fi
done < <(find tests/assets/obj -name '*.obj' -type f -size -65k -print0 2>/dev/null || true)
for target in "${targets[@]}"; do
  if [[ -d fuzz/seeds/$target ]]; then cp fuzz/seeds/"$target"/* "$seeds/$target/"; fi
  echo "fuzz.sh: ${target}_fuzz: $(find "$seeds/$target" -type f | wc -l) seeds"
done

# report TARGET LOG RC: what a failed run found, where its input is, and how
# to reproduce and keep it.
report() {
  local target=$1 log=$2 rc=$3
  echo "fuzz.sh: ${target}_fuzz FAILED (exit $rc); its report:" >&2
  # From the first line of the sanitizer's or libFuzzer's report to the end.
  awk '/^==[0-9]+==|^ERROR: libFuzzer|^tessera fuzz: |runtime error:|^SUMMARY:/ { on = 1 } on' "$log" | head -n 150 >&2
  local artifacts
  artifacts=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log")
  if [[ -n "$artifacts" ]]; then
    echo "fuzz.sh: reproducer: $artifacts" >&2
    echo "fuzz.sh: rerun it with $build/${target}_fuzz $artifacts; shrink it with" \
      "$build/${target}_fuzz -minimize_crash=1 -runs=100000 $artifacts; then commit it under fuzz/regressions/$target/" >&2
  fi
  echo "fuzz.sh: the whole log: $log" >&2
}

status=0

# The committed regression inputs, each run once.
for target in "${targets[@]}"; do
  mapfile -t inputs < <(find "fuzz/regressions/$target" -type f ! -name '.*' 2>/dev/null | sort)
  [[ ${#inputs[@]} -gt 0 ]] || continue
  log=$build/regressions-$target.log
  rc=0
  "$build/${target}_fuzz" "${limits[@]}" "${inputs[@]}" > "$log" 2>&1 || rc=$?
  if [[ $rc -ne 0 ]]; then
    report "$target" "$log" "$rc"
    status=1
  else
    echo "fuzz.sh: ${target}_fuzz: ${#inputs[@]} regression inputs pass"
  fi
done
[[ $status -eq 0 ]] || exit 1

# Both targets at once, each its own process and core. The first directory
# is the corpus libFuzzer adds to; the seeds are only read. Crash inputs go
# to artifacts/, emptied first so that an old one is never reported.
pids=()
for target in "${targets[@]}"; do
  rm -rf "$build/artifacts/$target"
  mkdir -p "$build/corpus/$target" "$build/artifacts/$target"
  # A hard stop well past -max_total_time, should libFuzzer itself hang.
  timeout $((seconds + 120)) "$build/${target}_fuzz" "${limits[@]}" -max_total_time="$seconds" \
    -dict="fuzz/$target.dict" -artifact_prefix="$build/artifacts/$target/" -print_final_stats=1 \
    "$build/corpus/$target" "$seeds/$target" > "$build/fuzz-$target.log" 2>&1 &
  pids+=($!)
done
for i in "${!targets[@]}"; do
  target=${targets[$i]}
  log=$build/fuzz-$target.log
  rc=0
  wait "${pids[$i]}" || rc=$?
  if [[ $rc -ne 0 ]]; then
    report "$target" "$log" "$rc"
    status=1
  else
    # libFuzzer's last progress line: runs, coverage, corpus.
    echo "fuzz.sh: ${target}_fuzz: no findings in ${seconds} s; $(grep -E '^#[0-9]+' "$log" | tail -n 1)"
  fi
done
exit $status
