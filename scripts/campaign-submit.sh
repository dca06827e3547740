#!/bin/bash
# Submits a fault campaign to Slurm: an array of N shard tasks and a merge job that runs when
# all of them succeeded.
#   scripts/campaign-submit.sh N PROJECT OUT [campaign options...]
# e.g. scripts/campaign-submit.sh 16 P.json runs/all-single --all-single --times 50
set -euo pipefail
if (($# < 3)); then
    echo "usage: $0 N PROJECT OUT [campaign options...]" >&2
    exit 2
fi
n=$1 project=$2 out=$3
shift 3
here=$(cd "$(dirname "$0")" && pwd)
# The options as shell words (campaign-shard.sh reads them back with their quoting).
CAMPAIGN_ARGS=$(printf '%q ' "$@")
export PROJECT=$project OUT=$out SHARDS=$n CAMPAIGN_ARGS
array=$(sbatch --parsable --array=0-$((n - 1)) --export=ALL "$here/campaign-shard.sh")
sbatch --parsable --dependency=afterok:"${array%%;*}" --export=ALL "$here/campaign-merge.sh"
