#!/bin/bash
# One shard of a fault campaign per Slurm array task (see campaign-submit.sh and docs/cli.md,
# "Shards and merge"). Runs anywhere else too: set SLURM_ARRAY_TASK_ID (the shard) and SHARDS.
#SBATCH --job-name=mavrisk-campaign
#SBATCH --cpus-per-task=2
#SBATCH --output=mavrisk-campaign-%A_%a.log
#SBATCH --requeue
#
# Environment:
#   PROJECT        the project file (with a stored design, or the design procedure runs per shard)
#   OUT            directory for the parts (part-<i>.jsonl: the flights streamed as they finish, so a
#                  task that was pre-empted or killed goes on from them when it runs again)
#   CAMPAIGN_ARGS  the campaign's options as shell words, e.g. '--all-single --times 50' or
#                  '--planners "RIP,RCP M1" --samples 200' (no --shard / --json)
#   SHARDS         number of shards N (default: SLURM_ARRAY_TASK_COUNT)
#   MAVRISK        the mavrisk executable (default: mavrisk on PATH)
set -euo pipefail
: "${PROJECT:?set PROJECT to the project file}" "${OUT:?set OUT to the output directory}"
shard=${SLURM_ARRAY_TASK_ID:?set SLURM_ARRAY_TASK_ID to the shard index}
shards=${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?set SHARDS to the number of shards}}
mavrisk=${MAVRISK:-mavrisk}
jobs=()
if [[ -n "${SLURM_CPUS_PER_TASK:-}" ]]; then jobs=(--jobs "$SLURM_CPUS_PER_TASK"); fi
options=()
eval "options=(${CAMPAIGN_ARGS:-})"  # shell words: quoted planner names keep their spaces
mkdir -p "$OUT"
exec "$mavrisk" campaign "$PROJECT" "${options[@]}" --shard "$shard/$shards" "${jobs[@]}" \
    --jsonl "$OUT/part-$shard.jsonl" --resume --quiet
