#!/bin/bash
# Merges the parts of a sharded fault campaign (the dependent job of campaign-submit.sh).
#SBATCH --job-name=mavrisk-campaign-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=mavrisk-campaign-merge-%j.log
#
# Environment: OUT (the directory of the parts; the result is OUT/campaign.json, OUT/campaign.csv),
# SHARDS (all of part-0.jsonl .. part-<SHARDS-1>.jsonl are merged: a missing or unfinished one is an
# error), MAVRISK.
set -euo pipefail
: "${OUT:?set OUT to the directory of the parts}" "${SHARDS:?set SHARDS to the number of shards}"
mavrisk=${MAVRISK:-mavrisk}
parts=()
for ((i = 0; i < SHARDS; ++i)); do parts+=("$OUT/part-$i.jsonl"); done
exec "$mavrisk" campaign merge "${parts[@]}" -o "$OUT/campaign.json" --csv "$OUT/campaign.csv"
