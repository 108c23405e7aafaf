#!/usr/bin/env python3
"""Pools the shards examples/drake_sweep.sh wrote (OUT_DIR/WORLD-SET-ARM.K.json,
`phd sim --json` reports of one trial each) into one line per run and per
world: task and replay successes, the judged peak constraint force (sensor
rate, the driver's estimate), Drake's per-step contact peaks, and why the
failures failed.

    examples/drake_sweep_summary.py OUT_DIR
"""

import collections
import json
import pathlib
import re
import statistics
import sys


def trials(out):
    """(world, set, arm) -> method -> [trial records]."""
    runs = collections.defaultdict(lambda: collections.defaultdict(list))
    for path in sorted(pathlib.Path(out).glob("*.json")):
        m = re.fullmatch(r"(.+)-(\d+)-(\w+)\.(\d+)\.json", path.name)
        if not m:
            continue
        report = json.loads(path.read_text())
        for method in report["methods"]:
            for t in method["trials"]:
                t["_tol"], t["_fmax"] = report["goal_tolerance_mm"], report["f_max_n"]
            runs[m.groups()[:3]][method["method"]].extend(method["trials"])
    return runs


def why(t):
    """Why a trial failed: its outcome, else the criterion it missed."""
    if t["outcome"] != "done":
        return t["outcome"].split(" (")[0][:60]
    if t["goal_error_mm"] > t["_tol"]:
        return "goal"
    return "force"


def line(label, ts):
    ok = sum(t["success"] for t in ts)
    f_c = [t["peak_constraint_force_n"] for t in ts]
    engine = [t["engine"]["peak_contact_force_n"] for t in ts if t.get("engine")]
    fails = collections.Counter(why(t) for t in ts if not t["success"])
    return (f"{label}: {ok}/{len(ts)}; judged f_c median {statistics.median(f_c):.2f} max {max(f_c):.2f} N; "
            f"Drake |f| per step median {statistics.median(engine):.2f} max {max(engine):.2f} N; "
            f"failures {dict(fails)}")


def main():
    runs = trials(sys.argv[1])
    per_world = collections.defaultdict(lambda: collections.defaultdict(list))
    for (world, set_, arm), methods in sorted(runs.items()):
        for method, ts in methods.items():
            print(line(f"{world} {arm} set {set_} {method}", ts))
            per_world[(world, arm)][method].extend(ts)
    for (world, arm), methods in sorted(per_world.items()):
        for method, ts in methods.items():
            print(line(f"ALL {world} {arm} {method}", ts))


if __name__ == "__main__":
    main()
