#!/bin/sh
# The session's measurement: 50 fresh sets per world from seed 70000 (never
# tuned on), in shards of 10 so that a cut-short run keeps what finished;
# join them with `phd eval-merge`. TRIALS per set and method (task, replay).
TRIALS=${TRIALS:-4}
for w in "$@"; do
  for k in 1 2 3 4 5; do
    nice -n 10 target/release/phd eval --world "$w" --sets 50 --shard "$k/5" \
      --trials "$TRIALS" --seed 70000 --threads 1 --json "eval/results/$w.shard$k.json" \
      > "eval/results/$w.shard$k.log" 2>&1
  done
done
