#!/usr/bin/env bash
# Builds plots' libFuzzer harnesses with clang under ASan + UBSan and runs
# each for a given time on a seed corpus made from data/.
#   tests/fuzzing/run.sh [SECONDS] [HARNESS...]   (default: 60 s, every harness)
# Builds in build-fuzz/ (PLOTS_BUILD_DIR to change), keeps each harness's
# growing corpus in build-fuzz/fuzz/corpus/HARNESS/ and any crash in
# build-fuzz/fuzz/findings/HARNESS/. Runs as many harnesses at a time as
# there are cores (PLOTS_FUZZ_JOBS to change; each uses one), each for the
# full time. Prints executions and coverage per harness; exits non-zero if
# any harness found a crash, a leak, a sanitizer report or a timeout.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
shift || true
harnesses=("$@")
if [ ${#harnesses[@]} -eq 0 ]; then
  harnesses=(demo_fuzzer continuous_demo_fuzzer craft_recipes_fuzzer craft_task_fuzzer plan_file_fuzzer learn_fuzzer parameter_spec_fuzzer)
fi
jobs=${PLOTS_FUZZ_JOBS:-$(nproc)}

build_dir=${PLOTS_BUILD_DIR:-build-fuzz}

command -v clang++ >/dev/null || { echo "fuzz: clang++ not found; run scripts/setup.sh" >&2; exit 2; }
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" -DPLOTS_SANITIZE=ON -DPLOTS_FUZZ=ON \
  -DPLOTS_BUILD_TESTS=OFF -DPLOTS_BUILD_BENCHMARKS=OFF >/dev/null
nice -n 10 cmake --build "$build_dir" --target "${harnesses[@]}" --parallel "$(nproc)"
fuzz_dir=$build_dir/fuzz

# The seed corpus: every JSON file the project ships, and a plan file of
# each kind. The learn harness reads one byte (agent and seed) before the
# demo, so its seeds are the demos behind each agent's byte.
seeds=$fuzz_dir/seeds
learn_seeds=$fuzz_dir/learn_seeds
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

# One harness: its log, and its exit status in a file for the summary.
run_harness() {
  local harness=$1
  local corpus=$fuzz_dir/corpus/$harness findings=$fuzz_dir/findings/$harness
  local seed_dir=$seeds
  [ "$harness" = learn_fuzzer ] && seed_dir=$learn_seeds
  rm -f "$fuzz_dir/$harness.status"
  mkdir -p "$corpus" "$findings"
  local status=0
  "$build_dir/tests/fuzzing/$harness" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 \
    -max_len=16384 -dict=tests/fuzzing/plots.dict -artifact_prefix="$findings/" -print_final_stats=1 \
    "$corpus" "$seed_dir" >"$fuzz_dir/$harness.log" 2>&1 || status=$?
  echo "$status" >"$fuzz_dir/$harness.status"
}

running=0
for harness in "${harnesses[@]}"; do
  if [ "$running" -ge "$jobs" ]; then wait -n || true; running=$((running - 1)); fi
  echo "fuzz: $harness for $seconds s"
  run_harness "$harness" &
  running=$((running + 1))
done
wait

status=0
for harness in "${harnesses[@]}"; do
  log=$fuzz_dir/$harness.log
  if [ "$(cat "$fuzz_dir/$harness.status")" != 0 ]; then
    echo "fuzz: $harness FAILED (see $log and $fuzz_dir/findings/$harness/)" >&2
    tail -40 "$log" >&2
    status=1
  fi
  # The last status line: executions, coverage (cov: edges, ft: features).
  grep -E '^#[0-9]+' "$log" | tail -1 | sed "s/^/fuzz: $harness: /"
  grep -E 'stat::number_of_executed_units|stat::average_exec_per_sec' "$log" | sed "s/^/fuzz: $harness: /"
done
exit $status
