#!/bin/bash
# Submits a fault campaign to Slurm: an array of N shard tasks and a merge job that runs when
# all of them succeeded.
#   scripts/campaign-submit.sh N PROJECT OUT [campaign options...]
# e.g. scripts/campaign-submit.sh 16 P.json runs/all-single --all-single --times 50
# Partition, account, time limit and the like: sbatch's own environment variables (SBATCH_PARTITION,
# SBATCH_ACCOUNT, SBATCH_TIMELIMIT, ...), which both jobs inherit; MAVRISK names the executable.
set -euo pipefail
if (($# < 3)); then
    echo "usage: $0 N PROJECT OUT [campaign options...]" >&2
    exit 2
fi
n=$1 project=$2 out=$3
shift 3
here=$(cd "${0%/*}" && pwd)
if ! [[ "$n" =~ ^[1-9][0-9]*$ ]]; then
    echo "$0: N: the number of shards must be a whole number >= 1, got '$n'" >&2
    exit 2
fi
if ! command -v sbatch >/dev/null; then
    echo "$0: sbatch is not on PATH: run this on a Slurm login node (or load its module)" >&2
    exit 1
fi
# An array of N tasks has the indices 0..N-1, which the cluster's MaxArraySize must admit.
max_array=$( (scontrol show config 2>/dev/null || true) | sed -n 's/^MaxArraySize *= *\([0-9]*\).*/\1/p')
if [[ -n "$max_array" ]] && ((n > max_array)); then
    echo "$0: N: $n shards need array indices up to $((n - 1)), more than this cluster's MaxArraySize $max_array allows" >&2
    exit 1
fi
if [[ ! -f "$project" ]]; then
    echo "$0: PROJECT: '$project' is not a file" >&2
    exit 1
fi
# The options as shell words (campaign-shard.sh reads them back with their quoting).
CAMPAIGN_ARGS=$(printf '%q ' "$@")
export PROJECT=$project OUT=$out SHARDS=$n CAMPAIGN_ARGS
array=$(sbatch --parsable --array=0-$((n - 1)) --export=ALL "$here/campaign-shard.sh")
sbatch --parsable --dependency=afterok:"${array%%;*}" --export=ALL "$here/campaign-merge.sh"
