#!/bin/sh
# Demonstration sets taught in Drake beside phd-sim's of the same seeds:
# for each world and set, `phd demonstrate --engine drake` (the simulated
# human on the gravity-compensated iiwa, runtime/peers/drake_teacher.py)
# recorded live by `phd record --lcm` and analysed for the iiwa, and
# `phd demonstrate` (phd-sim) analysed the same way. Then
#   cargo run --release --example taught_figures -- OUT_DIR
# prints the figures. Needs root (a network namespace for udpm) and
# target/drake-venv.
#   examples/teach_sweep.sh OUT_DIR "corner lid_on_box" "70000 70001" 10
set -eu
out=$1; worlds=$2; sets=$3; count=$4
phd=${PHD:-target/release/phd}
urdf=runtime/peers/models/kuka_iiwa_primitive.urdf
url="udpm://239.255.76.74:7674?ttl=0"
ns="phd-teach-$$"
ip netns add "$ns"
trap 'ip netns delete "$ns"' EXIT
ip -n "$ns" link set lo up
ip -n "$ns" link set lo multicast on
ip -n "$ns" route add 224.0.0.0/4 dev lo
for world in $worlds; do
  for set in $sets; do
    d="$out/$world-$set"
    mkdir -p "$d/drake" "$d/sim"
    if [ ! -f "$d/drake/recorded" ]; then
      rm -rf "$d/drake/rec" "$d/drake/truth"
      ip netns exec "$ns" timeout 7200 "$phd" record --lcm "$url" --arm drake-iiwa \
        --robot "$urdf" --world "$world" --demos "$count" --silence-s 120 \
        --out "$d/drake/rec" >"$d/drake/record.out" 2>"$d/drake/record.err" &
      rec=$!
      ip netns exec "$ns" timeout 7200 "$phd" demonstrate --engine drake --world "$world" \
        --seed "$set" --count "$count" --lcm "$url" --out "$d/drake/truth" >"$d/drake/teach.out" 2>&1 || true
      wait "$rec" && touch "$d/drake/recorded" || true
    fi
    "$phd" analyze "$d/drake/rec" --robot "$urdf" -o "$d/drake/task.phd" \
      --json "$d/drake/analysis.json" --force >"$d/drake/analyze.out" 2>&1 || true
    [ -d "$d/sim/demos" ] || "$phd" demonstrate --world "$world" --seed "$set" \
      --count "$count" --out "$d/sim/demos" >/dev/null
    "$phd" analyze "$d/sim/demos" --robot "$urdf" -o "$d/sim/task.phd" \
      --json "$d/sim/analysis.json" --force >"$d/sim/analyze.out" 2>&1 || true
    echo "$world $set done"
  done
done
