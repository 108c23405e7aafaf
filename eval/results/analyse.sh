#!/bin/sh
# How many of 200 fresh sets per world analyse and check (no trials):
# `phd eval --trials 0`, sets from seed 70000 (never tuned on), in shards of
# 50 so that a cut-short run keeps what finished; join them with
# `phd eval-merge`. Release binary, niced; about a second per set.
#   eval/results/analyse.sh obstacles2d lid_on_box obstacles3d corner
for w in "$@"; do
  for k in 1 2 3 4; do
    nice -n 10 target/release/phd eval --world "$w" --sets 200 --shard "$k/4" \
      --trials 0 --seed 70000 --threads 1 --json "eval/results/$w.analyse$k.json" \
      > "eval/results/$w.analyse$k.log" 2>&1
  done
done
