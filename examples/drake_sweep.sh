#!/bin/sh
# Generated scripts on the Drake peer: for each world and arm, fresh
# demonstration sets (10 demonstrations each), analysed for the arm
# (`phd analyze --robot`), each run in lock-step on misaligned workpieces
# (`phd scene --seed`: the world's full misalignment range). One line per
# trial: world, arm, set, trial seed, outcome, goal error (mm), peak contact
# and constraint force from Drake's ContactResults (N), steps, steps/s.
# Needs root (a network namespace for udpm) and target/drake-venv.
#   examples/drake_sweep.sh OUT_DIR "corner lid_on_box" "iiwa panda" "70000 70001" 5
set -eu
out=$1; worlds=$2; arms=$3; sets=$4; trials=$5
phd=${PHD:-target/release/phd}
python=target/drake-venv/bin/python
url="udpm://239.255.76.73:7673?ttl=0"
ns="phd-sweep-$$"
ip netns add "$ns"
trap 'ip netns delete "$ns"' EXIT
ip -n "$ns" link set lo up
ip -n "$ns" link set lo multicast on
ip -n "$ns" route add 224.0.0.0/4 dev lo
mkdir -p "$out"
for world in $worlds; do
  for set in $sets; do
    demos="$out/$world-$set"
    [ -d "$demos" ] || "$phd" demonstrate --world "$world" --count 10 --seed "$set" --out "$demos" >/dev/null
    for arm in $arms; do
      case $arm in
        iiwa) urdf=runtime/peers/models/kuka_iiwa_primitive.urdf ;;
        panda) urdf=runtime/peers/models/franka_panda_primitive.urdf ;;
      esac
      script="$out/$world-$set-$arm.phd"
      if ! "$phd" analyze "$demos" --robot "$urdf" -o "$script" --force >/dev/null 2>"$script.err"; then
        echo "$world $arm $set - not-analysed"; continue
      fi
      t=0
      while [ "$t" -lt "$trials" ]; do
        seed=$((set * 100 + t))
        scene="$out/$world-$arm-$seed.json"
        "$phd" scene --world "$world" --seed "$seed" --robot "$urdf" --out "$scene" 2>/dev/null
        ip netns exec "$ns" env LCM_DEFAULT_URL="$url" timeout 900 "$python" runtime/peers/drake_iiwa.py \
          --scene "$scene" --arm "$arm" --lock-step --idle-s 5 --max-steps 60000 >"$scene.peer" 2>/dev/null &
        peer=$!
        ip netns exec "$ns" timeout 900 "$phd" run "$script" --robot "$urdf" --arm "drake-$arm" \
          --lock-step --lcm "$url" 2>"$scene.run" || true
        wait "$peer" || true
        outcome=$(grep -o ': done (\|: safe stop[^(]*\|: failed[^(]*' "$scene.run" | head -1 | tr -d ':( ' || true)
        "$python" -c 'import json,sys
s=json.loads([l for l in open(sys.argv[1]) if l.startswith("{")][-1])
print(f"{s[\"goal_error_mm\"]:.1f} {s[\"peak_contact_force_n\"]:.1f} {s[\"peak_constraint_force_n\"]:.1f} {s[\"steps\"]} {s[\"steps_per_s\"]}")' "$scene.peer" \
          | sed "s/^/$world $arm $set $seed ${outcome:-none} /"
        t=$((t + 1))
      done
    done
  done
done
