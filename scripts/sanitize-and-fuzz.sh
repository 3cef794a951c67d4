#!/usr/bin/env bash
# The unit tests under AddressSanitizer and UndefinedBehaviorSanitizer, then the scene parser
# and the checkpoint reader under libFuzzer for a fixed budget. Part of the README's test
# command and of CI.
#   bash scripts/sanitize-and-fuzz.sh            CI: a fixed seed and a fixed number of inputs
#                                                (30-40 s each here), so that CI is repeatable
#   bash scripts/sanitize-and-fuzz.sh SECONDS    exploration: a fresh seed, SECONDS each
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-}
if [ -n "$seconds" ]; then
  budget() { echo "-max_total_time=$seconds"; }
else
  # The counts take 32 s and 37 s here; the time cap only guards a much slower machine.
  budget() { echo "-seed=1 -runs=$1 -max_total_time=300"; }
fi

echo "== unit tests under ASan + UBSan"
# -O1: a quick build that still runs the tests at a useful speed; -g1: line tables for the reports,
# a fifth less compile time than -g.
cmake -S "$here" -B "$here/build-asan" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g1" -DSHAKER_RENDER=OFF -DSHAKER_SANITIZE=ON >/dev/null
cmake --build "$here/build-asan" -j"$(nproc)" --target test_shaker test_theory
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# Leaks inside libhdf5 on damaged files (the checkpoint and run.h5 damage tests) are HDF5's.
export LSAN_OPTIONS=suppressions="$here/fuzz/lsan-hdf5.supp"
# The [physics] cases are long statistical runs; the rest exercise every code path. ~[.] keeps
# out the hidden benchmarks (calibration tables, timings), which a spec of exclusions alone lets in.
# Two shards side by side, one a core, each with its log, of about 3.5 min each here: the engine
# and run cases, and the rest with the theory (the split follows the cases' times, --durations yes).
asan_shard() {
  local log="$1"; shift
  if (cd "$here/build-asan/tests" && "$@") >"$log" 2>&1; then tail -n 2 "$log"; return 0; fi
  cat "$log"
  return 1
}
asan_shard "$here/build-asan/asan-runs.log" ./test_shaker "[engine]~[physics]~[.],[run]~[physics]~[.]" &
runs=$!
asan_shard "$here/build-asan/asan-rest.log" sh -c './test_shaker "~[engine]~[run]~[physics]~[.]" && ./theory/test_theory' &
rest=$!
failed=0
wait "$runs" || failed=1
wait "$rest" || failed=1
[ "$failed" = 0 ]

# A fuzzer's report of a crash comes before its final statistics: show both when it fails.
run_fuzzer() {
  local log="$1"; shift
  local status=0
  "$@" >"$log" 2>&1 || status=$?  # (after `if cmd; then ...; fi`, $? is the if's 0, not cmd's)
  if [ "$status" = 0 ]; then tail -n 12 "$log"; return 0; fi
  grep -m 60 -E "runtime error|ERROR|SUMMARY|^ *#[0-9]+ |Test unit written|Base64" "$log" || true
  tail -n 8 "$log"
  return "$status"
}

echo "== scene parser under libFuzzer"
fuzz="$here/build-asan/scene_fuzzer"
# NDEBUG as in the product: toml++ (compiled in here, so that the fuzzer sees its branches)
# has internal assertions that fire before its own graceful error for some malformed keys.
# -fno-sanitize=unreachable: toml++ 3.3.0 reaches its own TOML_UNREACHABLE in a unicode table
# on some bytes (tests/data/fuzz/bad_unicode_value.toml) and then reports a clean parse error;
# both inputs found so far are regression tests (tests/CMakeLists.txt, cli: fuzz_*).
clang++-14 -std=c++20 -O1 -g -DNDEBUG -fsanitize=fuzzer,address,undefined -fno-sanitize=unreachable -I"$here/include" -I"$here/src" -I/usr/include/eigen3 \
  "$here/fuzz/scene_fuzzer.cpp" "$here/src/scene/scene.cpp" "$here/src/scene/closest_name.cpp" "$here/src/scene/names.cpp" \
  "$here/src/engine/box_motion.cpp" "$here/src/engine/species_tables.cpp" -ltomlplusplus -lfmt -o "$fuzz"
corpus="$here/build-asan/scene-corpus"
mkdir -p "$corpus"
cp "$here"/scenes/*.toml "$here"/tests/data/*.toml "$here"/tests/data/fuzz/*.toml "$corpus"/
run_fuzzer "$here/build-asan/scene_fuzzer.log" "$fuzz" $(budget 150000) -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$here/build-asan/" "$corpus"

echo "== checkpoint reader under libFuzzer"
# The reader, the scene it holds and the engine's and schedule's validation, as --resume runs
# them. HDF5 checksums its metadata and (Fletcher-32) every chunk, so most mutations are
# refused at the door; those that pass must meet the validation.
fuzz="$here/build-asan/checkpoint_fuzzer"
clang++-14 -std=c++20 -O1 -g -DNDEBUG -fsanitize=fuzzer,address,undefined -fno-sanitize=unreachable \
  -I"$here/include" -I"$here/src" -I/usr/include/eigen3 -I/usr/include/hdf5/serial \
  "$here/fuzz/checkpoint_fuzzer.cpp" "$here/src/io/checkpoint.cpp" "$here/src/run/run_checkpoint.cpp" \
  "$here/src/engine/event_loop.cpp" "$here/src/engine/event_loop_checkpoint.cpp" "$here/src/engine/event_loop_species.cpp" \
  "$here/src/engine/event_loop_mixture.cpp" "$here/src/engine/species_tables.cpp" "$here/src/scene/scene.cpp" \
  "$here/src/scene/closest_name.cpp" "$here/src/scene/names.cpp" "$here/src/engine/box_motion.cpp" \
  "$here/src/run/cycle_table.cpp" "$here/src/run/velocity_histograms.cpp" "$here/src/run/density_profiles.cpp" "$here/src/run/distributions.cpp" \
  "$here/src/run/statistics.cpp" \
  -L/usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5 -ltomlplusplus -lfmt -o "$fuzz"
corpus="$here/build-asan/checkpoint-corpus"
mkdir -p "$corpus"
# Seeds: small checkpoints of a smooth and a rough run, written by the Release build.
for extra in "" "--set system.beta=0.2 --set system.tc=1e-4 --set system.wall_rule=\"paper\""; do
  seed="$here/build-asan/checkpoint-seed"
  rm -rf "$seed"
  # shellcheck disable=SC2086
  "$here/build/shaker" run "$here/scenes/demo.toml" --set system.N=8 --set system.rho=0.1 --set render.frames_every=0 \
    --set output.h5md=false --set output.timeseries=false --set output.histogram_bins=5 $extra \
    --out "$seed" --stop-after 2 >/dev/null || [ $? -eq 130 ]  # 130: interrupted, as asked
  cp "$seed/checkpoint.h5" "$corpus/seed-$(printf '%s' "$extra" | md5sum | cut -c1-8).h5"
done
cp "$here"/tests/data/fuzz/*.h5 "$corpus"/ 2>/dev/null || true
run_fuzzer "$here/build-asan/checkpoint_fuzzer.log" "$fuzz" $(budget 12000) -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$here/build-asan/checkpoint-" "$corpus"
