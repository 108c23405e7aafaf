#!/bin/sh
# Generated scripts on the Drake peer: for each world and demonstration set
# (10 demonstrations, `phd demonstrate --seed SET`), the script analysed
# for the arm's model (`phd analyze --robot`), then `phd sim --engine
# drake` within the demonstrated misalignment range (trial seeds SET*100 +
# i) beside the replay baseline on the same arm. The trials run as shards
# (`--trials MAX --shard K/MAX`, one trial each) in rounds over all the
# runs, JOBS at a time, so that a sweep cut short has as many trials of
# each run; OUT_DIR/WORLD-SET-ARM.K.json are the shards (`phd sim-merge`
# joins a complete set), examples/drake_sweep_summary.py pools them.
# No network or root needed: each trial's peer runs over a pipe.
#   examples/drake_sweep.sh OUT_DIR "corner lid_on_box" "iiwa" "70000 70001" MAX [JOBS]
set -eu
out=$1; worlds=$2; arms=$3; sets=$4; max=$5; jobs=${6:-2}
phd=${PHD:-target/release/phd}
mkdir -p "$out"
runs=""
for world in $worlds; do
  for set in $sets; do
    demos="$out/$world-$set"
    [ -d "$demos" ] || "$phd" demonstrate --world "$world" --count 10 --seed "$set" --out "$demos" >/dev/null
    for arm in $arms; do
      case $arm in
        iiwa) urdf=runtime/peers/models/kuka_iiwa_primitive.urdf ;;
        panda) urdf=runtime/peers/models/franka_panda_primitive.urdf ;;
      esac
      run="$out/$world-$set-$arm"
      if "$phd" analyze "$demos" --robot "$urdf" -o "$run.phd" --force >/dev/null 2>"$run.err"; then
        runs="$runs $world:$set:$arm"
      else
        echo "$world $arm $set: not analysed ($(head -1 "$run.err"))"
      fi
    done
  done
done
k=1
while [ "$k" -le "$max" ]; do
  for r in $runs; do echo "$r:$k" | tr : ' '; done
  k=$((k + 1))
done | OUT="$out" PHD="$phd" MAX="$max" xargs -P "$jobs" -n 4 sh -c '
  world=$1 set=$2 arm=$3 k=$4
  run="$OUT/$world-$set-$arm"
  start=$(date +%s)
  if "$PHD" sim "$run.phd" --world "$world" --engine drake --arm "$arm" --trials "$MAX" --shard "$k/$MAX" \
      --seed "$((set * 100))" --demos "$OUT/$world-$set" --baseline replay --json "$run.$k.json" >/dev/null 2>"$run.$k.err"; then
    echo "$world $arm $set shard $k: $(($(date +%s) - start)) s"
  else
    echo "$world $arm $set shard $k: FAILED ($(tail -1 "$run.$k.err"))"
  fi
' sh
