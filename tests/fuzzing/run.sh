#!/usr/bin/env bash
# Builds plots' libFuzzer harnesses with clang under ASan + UBSan and runs
# each for a given time on a seed corpus made from data/.
#   tests/fuzzing/run.sh [SECONDS] [HARNESS...]   (default: 60 s, every harness)
# Builds in build-fuzz/ (PLOTS_BUILD_DIR to change), keeps each harness's
# growing corpus in build-fuzz/corpus/HARNESS/ and any crash in
# build-fuzz/findings/HARNESS/. Prints executions and coverage per harness;
# exits non-zero if any harness found a crash, a leak, a sanitizer report or
# a timeout.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
shift || true
harnesses=("$@")
if [ ${#harnesses[@]} -eq 0 ]; then
  harnesses=(demo_fuzzer continuous_demo_fuzzer craft_recipes_fuzzer craft_task_fuzzer plan_file_fuzzer learn_fuzzer parameter_spec_fuzzer)
fi
build_dir=${PLOTS_BUILD_DIR:-build-fuzz}

command -v clang++ >/dev/null || { echo "fuzz: clang++ not found; run scripts/setup.sh" >&2; exit 2; }
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" -DPLOTS_SANITIZE=ON -DPLOTS_FUZZ=ON \
  -DPLOTS_BUILD_TESTS=OFF -DPLOTS_BUILD_BENCHMARKS=OFF >/dev/null
nice -n 10 cmake --build "$build_dir" --target "${harnesses[@]}" --parallel "$(nproc)"

# The seed corpus: every JSON file the project ships, and a plan file. The
# learn harness reads one byte (agent and seed) before the demo, so its
# seeds are the demos behind each agent's byte.
seeds=$build_dir/seeds
learn_seeds=$build_dir/learn_seeds
rm -rf "$seeds" "$learn_seeds" && mkdir -p "$seeds" "$learn_seeds"
find data -name '*.json' -exec cp {} "$seeds"/ \;
cp tests/fuzzing/seeds/* "$seeds"/
for demo in data/demos/*.json; do
  for byte in A B C D E; do
    { printf '%s' "$byte"; cat "$demo"; } >"$learn_seeds/$byte-$(basename "$demo")"
  done
done

export PLOTS_DATA_DIR=$PWD/data
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for harness in "${harnesses[@]}"; do
  corpus=$build_dir/corpus/$harness
  findings=$build_dir/findings/$harness
  mkdir -p "$corpus" "$findings"
  log=$build_dir/$harness.log
  echo "fuzz: $harness for $seconds s"
  if ! "$build_dir/tests/fuzzing/$harness" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 \
       -max_len=16384 -dict=tests/fuzzing/plots.dict -artifact_prefix="$findings/" -print_final_stats=1 \
       "$corpus" "$([ "$harness" = learn_fuzzer ] && echo "$learn_seeds" || echo "$seeds")" >"$log" 2>&1; then
    echo "fuzz: $harness FAILED (see $log and $findings/)" >&2
    tail -40 "$log" >&2
    status=1
  fi
  # The last status line: executions, coverage (cov: edges, ft: features).
  grep -E '^#[0-9]+' "$log" | tail -1 | sed "s/^/fuzz: $harness: /"
  grep -E 'stat::number_of_executed_units|stat::average_exec_per_sec' "$log" | sed "s/^/fuzz: $harness: /"
done
exit $status
