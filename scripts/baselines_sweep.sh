#!/usr/bin/env bash
# The hyperparameter sweep behind the policy-gradient baselines' per-domain
# defaults (docs/baselines.md, "The sweep"): every setting of a small grid
# as an agent spec, run by plots-bench on the given environments for a few
# seeds, one CSV row per run. docs/baselines-sweep.csv is its recorded output.
#
#   scripts/baselines_sweep.sh OUT.csv [ENVS [SEEDS]]
#
# ENVS defaults to gem,piano (seconds a run; island and cpr take minutes a
# run and were not swept), SEEDS to 3. Build plots-bench first; the build
# directory is $PLOTS_BUILD_DIR, else build/.
#
# The grid. pg and gail: learning_rate x batch_episodes x width x
# entropy_bonus, 2 values each (16 settings). modular: learning_rate x
# entropy_bonus around psketch's own settings (6 settings; psketch's batch
# and width kept).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 1 ] || [ $# -gt 3 ]; then
  sed -n 2,16p "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
out=$1
envs=${2:-gem,piano}
seeds=${3:-3}
bench=${PLOTS_BUILD_DIR:-build}/apps/plots-bench

specs=()
for agent in pg gail; do
  for rate in 0.001 0.003; do
    for batch in 8 16; do
      for width in 64 128; do
        for entropy in 0.03 0.1; do
          specs+=("$agent(learning_rate=$rate,batch_episodes=$batch,width=$width,entropy_bonus=$entropy)")
        done
      done
    done
  done
done
for rate in 0.001 0.003; do
  for entropy in 0.001 0.03 0.1; do
    specs+=("modular(learning_rate=$rate,entropy_bonus=$entropy)")
  done
done

agents=$(IFS=,; echo "${specs[*]}")
exec "$bench" --envs "$envs" --agents "$agents" --seeds "$seeds" --jobs "$(nproc)" --csv "$out"
