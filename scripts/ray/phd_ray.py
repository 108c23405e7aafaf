#!/usr/bin/env python3
"""Runs a `phd eval` or `phd sim` Monte Carlo run as shards on Ray.

Each shard K of N is one Ray task that calls the `phd` binary with
`--shard K/N --json -` and returns the shard's JSON; the driver prints a
line as each shard finishes, retries a shard whose task failed, keeps one
result per shard (a retried shard is never counted twice), and merges the N
results with `phd eval-merge` / `phd sim-merge`. Every trial and set is
seeded by its index, so the merged report is byte for byte the report of
the same command run on one machine.

    # a local Ray instance of 2 workers, bound to 127.0.0.1, stopped at the end
    scripts/ray/phd_ray.py --workers 2 --shards 4 --json eval.json -- \\
        eval --world corner --sets 50 --trials 40 --seed 70000

    # a running cluster (the `phd` binary at --phd on every node; input files
    # of `phd sim` at the same paths on every node)
    scripts/ray/phd_ray.py --address ray-head:6379 --shards 64 --json eval.json -- \\
        eval --world corner --sets 200 --trials 40 --seed 70000

The venv: scripts/setup_ray.sh (target/ray-venv, ray pinned in
scripts/ray/requirements-ray.txt). See scripts/ray/README.md.
"""

import argparse
import os
import secrets
import shutil
import subprocess
import sys
import tempfile
import time

MERGE = {"eval": "eval-merge", "sim": "sim-merge"}


def parse_args(argv):
    p = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    where = p.add_mutually_exclusive_group(required=True)
    where.add_argument("--address", help="a running Ray cluster (host:port or ray://host:port)")
    where.add_argument(
        "--workers",
        type=int,
        help="start a local Ray instance of this many CPUs on 127.0.0.1 and stop it at the end",
    )
    p.add_argument("--shards", type=int, required=True, help="N: the run is split into N shards")
    p.add_argument("--phd", default=shutil.which("phd") or "phd", help="the phd binary (on every node)")
    p.add_argument("--retries", type=int, default=2, help="times a failed shard is run again")
    p.add_argument("--cpus-per-shard", type=int, default=1, help="Ray CPUs (and phd --threads) per shard")
    p.add_argument("--json", default="-", help="the merged report (default: standard output)")
    p.add_argument(
        "--fail-first-attempt",
        type=int,
        action="append",
        default=[],
        metavar="K",
        help="testing: shard K's first attempt runs phd, then fails as a crashed node would",
    )
    p.add_argument("command", nargs=argparse.REMAINDER, help="-- eval|sim ARGS…")
    args = p.parse_args(argv)
    if args.command and args.command[0] == "--":
        args.command = args.command[1:]
    if not args.command or args.command[0] not in MERGE:
        p.error("the command after -- must be `eval …` or `sim …`")
    if args.shards < 1 or (args.workers is not None and args.workers < 1):
        p.error("--shards and --workers must be at least 1")
    if any(a == "--shard" or a.startswith("--shard=") or a == "--json" for a in args.command):
        p.error("the driver sets --shard and --json itself")
    return args


def shard_command(args, k):
    """The phd command line of shard k (1-based)."""
    cmd = [args.phd, *args.command, "--shard", f"{k}/{args.shards}", "--json", "-"]
    if not any(a == "--threads" or a.startswith("--threads=") for a in args.command):
        cmd += ["--threads", str(args.cpus_per_shard)]
    return cmd


def run_shard(cmd, k, fail_marker):
    """One Ray task: phd on shard k; its JSON, or an exception Ray retries."""
    out = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "LCM_DEFAULT_URL": "memq://"})
    if fail_marker and not os.path.exists(fail_marker):
        open(fail_marker, "w").close()
        raise RuntimeError(f"shard {k}: injected failure after its run")
    if out.returncode != 0:
        raise RuntimeError(f"shard {k}: phd exited {out.returncode}: {out.stderr.strip()[-2000:]}")
    return k, out.stdout


def start_ray(args, temp):
    """Connects to the cluster, or starts a local instance on loopback only."""
    if args.workers is not None:
        # Read when ray is imported: the node's address is then the
        # loopback address, not the host's outward one.
        os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"
        # A token for this instance alone, kept out of ~/.ray.
        os.environ.setdefault("RAY_AUTH_MODE", "token")
        os.environ.setdefault("RAY_AUTH_TOKEN", secrets.token_hex(16))
    import ray

    if args.workers is not None:
        ray.init(
            address="local",
            num_cpus=args.workers,
            include_dashboard=False,
            object_store_memory=100 * 1024 * 1024,
            log_to_driver=False,
            _temp_dir=temp,
        )
    else:
        ray.init(address=args.address, log_to_driver=False)
    return ray


def collect(ray, args, pending, started, markers):
    """Waits for the shards; one result each, progress as they finish."""
    results = {}
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        for ref in done:
            try:
                k, text = ray.get(ref)
            except Exception as e:  # the task failed after all its retries
                for r in pending:
                    ray.cancel(r, force=True)
                raise SystemExit(f"phd_ray: a shard failed after {args.retries} retries: {e}")
            if k in results:  # cannot happen with one task per shard; never count twice
                continue
            results[k] = text
            retried = " after a failed attempt" if markers.get(k) and os.path.exists(markers[k]) else ""
            print(
                f"phd_ray: shard {k}/{args.shards} done{retried} ({len(results)} of {args.shards}, "
                f"{time.time() - started:.1f} s)",
                file=sys.stderr,
                flush=True,
            )
    return results


def merge(args, results, temp):
    """The shards' JSON merged by phd, written to --json."""
    files = []
    for k in sorted(results):
        path = os.path.join(temp, f"shard_{k}.json")
        with open(path, "w") as f:
            f.write(results[k])
        files.append(path)
    cmd = [args.phd, MERGE[args.command[0]], *files, "--json", args.json]
    out = subprocess.run(cmd)
    if out.returncode != 0:
        raise SystemExit(f"phd_ray: {' '.join(cmd[:2])} failed ({out.returncode})")


def main(argv):
    args = parse_args(argv)
    started = time.time()
    temp = tempfile.mkdtemp(prefix="phd-ray-")
    try:
        ray = start_ray(args, os.path.join(temp, "ray"))
        try:
            task = ray.remote(num_cpus=args.cpus_per_shard, max_retries=args.retries, retry_exceptions=True)(
                run_shard
            )
            markers = {k: os.path.join(temp, f"failed_{k}") for k in args.fail_first_attempt}
            pending = [
                task.remote(shard_command(args, k), k, markers.get(k)) for k in range(1, args.shards + 1)
            ]
            print(f"phd_ray: {args.shards} shards submitted", file=sys.stderr, flush=True)
            results = collect(ray, args, pending, started, markers)
        finally:
            ray.shutdown()
        merge(args, results, temp)
    finally:
        shutil.rmtree(temp, ignore_errors=True)
    print(f"phd_ray: merged {len(results)} shards in {time.time() - started:.1f} s", file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv[1:])
