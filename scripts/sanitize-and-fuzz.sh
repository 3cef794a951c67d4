#!/usr/bin/env bash
# The unit tests under AddressSanitizer and UndefinedBehaviorSanitizer, then the scene parser
# under libFuzzer for a fixed budget. Part of the README's test command and of CI.
#   bash scripts/sanitize-and-fuzz.sh [FUZZ_SECONDS]   (default 60)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}

echo "== unit tests under ASan + UBSan"
# -O1: a quick build that still runs the tests at a useful speed.
cmake -S "$here" -B "$here/build-asan" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g" -DSHAKER_RENDER=OFF -DSHAKER_SANITIZE=ON >/dev/null
cmake --build "$here/build-asan" -j"$(nproc)" --target test_shaker test_theory
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# The [physics] cases are long statistical runs; the rest exercise every code path.
(cd "$here/build-asan/tests" && ./test_shaker "~[physics]" && ./theory/test_theory)

echo "== scene parser under libFuzzer for ${seconds} s"
fuzz="$here/build-asan/scene_fuzzer"
# NDEBUG as in the product: toml++ (compiled in here, so that the fuzzer sees its branches)
# has internal assertions that fire before its own graceful error for some malformed keys.
# -fno-sanitize=unreachable: toml++ 3.3.0 reaches its own TOML_UNREACHABLE in a unicode table
# on some bytes (tests/data/fuzz/bad_unicode_value.toml) and then reports a clean parse error;
# both inputs found so far are regression tests (tests/CMakeLists.txt, cli: fuzz_*).
clang++-14 -std=c++20 -O1 -g -DNDEBUG -fsanitize=fuzzer,address,undefined -fno-sanitize=unreachable -I"$here/include" -I/usr/include/eigen3 \
  "$here/fuzz/scene_fuzzer.cpp" "$here/src/scene.cpp" "$here/src/box_motion.cpp" \
  -ltomlplusplus -lfmt -o "$fuzz"
corpus="$here/build-asan/scene-corpus"
mkdir -p "$corpus"
cp "$here"/scenes/*.toml "$here"/tests/data/*.toml "$here"/tests/data/fuzz/*.toml "$corpus"/
"$fuzz" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$here/build-asan/" "$corpus" 2>&1 | tail -n 12
