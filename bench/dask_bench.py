#!/usr/bin/env python3
"""Units per second of pmtok.dask with 1..N workers against `pmtok dataset --jobs 1..N` on the same
units, and Dask's overhead per shard. A benchmark, not a test: it prints figures and ratios and
asserts nothing about time (docs/performance.md, *Distributed builds*).

usage: PYTHONPATH=build/python /usr/bin/python3 bench/dask_bench.py [--corpus DIR] [--augment 4]
           [--shard-size 50] [--workers 2] [--repeat 1] [--cli build/pmtok]

Every run writes a fresh directory; all of them must hold the same bytes (checked, printed). Each
LocalCluster is started before its run and its start-up is reported apart. The default shard size
here is small so that 2 workers get a balanced share of 1 200 units; the overhead per shard is then
compared with the work of a shard of `pmtok dataset`'s default size (1000 units).
"""

import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

import distributed

import pmtok
import pmtok.dask

ROOT = pathlib.Path(__file__).resolve().parents[1]


def dataset_bytes(folder):
    out = {}
    for p in sorted(folder.iterdir()):
        data = p.read_bytes()
        if p.name == "summary.json":
            s = json.loads(data)
            s.pop("timing")
            data = json.dumps(s, sort_keys=True).encode()
        out[p.name] = data
    return out


def timed(fn):
    start = time.monotonic()
    result = fn()
    return time.monotonic() - start, result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--corpus", default=str(ROOT.parent / "shared" / "corpus" / "dev"))
    ap.add_argument("--augment", type=int, default=4)
    ap.add_argument("--shard-size", type=int, default=50)
    ap.add_argument("--workers", type=int, default=2, help="the largest worker / job count (from 1)")
    ap.add_argument("--repeat", type=int, default=1, help="runs per configuration; the fastest counts")
    ap.add_argument("--cli", default=os.environ.get("PMTOK_CLI", str(ROOT / "build" / "pmtok")))
    a = ap.parse_args()

    inputs = [a.corpus]
    units = len(pmtok.expand_inputs(inputs)) * a.augment
    options = dict(shard_size=a.shard_size, augment=a.augment)
    cli_options = ["--shard-size", str(a.shard_size), "--augment", str(a.augment)]
    shards = -(-units // a.shard_size)
    print(f"{units} units ({a.corpus}, --augment {a.augment}), {shards} shards of {a.shard_size}; "
          f"{os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}")
    scratch = pathlib.Path(tempfile.mkdtemp(prefix="pmtok-dask-bench-"))
    results, outputs, work = {}, [], {}
    try:
        for n in range(1, a.workers + 1):
            best = None
            for r in range(a.repeat):
                out = scratch / f"cli-j{n}-{r}"
                wall, _ = timed(lambda: subprocess.run([a.cli, "dataset", *inputs, "--out", str(out), *cli_options,
                                                        "--jobs", str(n)], capture_output=True))
                outputs.append(out)
                best = wall if best is None else min(best, wall)
            results[("cli", n)] = best
            print(f"  pmtok dataset --jobs {n}: {best:7.2f} s  {units / best:7.1f} units/s", flush=True)
        for n in range(1, a.workers + 1):
            best = None
            for r in range(a.repeat):
                start_up, cluster = timed(lambda: pmtok.dask.local_cluster(n))
                with cluster, distributed.Client(cluster) as client:
                    client.wait_for_workers(n)
                    out = scratch / f"dask-w{n}-{r}"
                    last = []
                    wall, _ = timed(lambda: pmtok.dask.build_dataset(inputs, str(out), client=client,
                                                                      progress=last.append, **options))
                    outputs.append(out)
                if best is None or wall < best[0]:
                    best = (wall, start_up, last[-1].work_seconds)
            results[("dask", n)] = best[0]
            work[n] = best[2]
            print(f"  pmtok.dask {n} worker{'s' if n > 1 else ' '}: {best[0]:7.2f} s  {units / best[0]:7.1f} units/s"
                  f"  (cluster start-up {best[1]:.1f} s, not counted; the shards' own work {best[2]:.2f} s)", flush=True)

        same = all(dataset_bytes(o) == dataset_bytes(outputs[0]) for o in outputs[1:])
        print(f"  every output the same bytes: {'yes' if same else 'NO'}")
        top = a.workers
        print("ratios:")
        print(f"  speed-up, {top} workers over 1:        {results[('dask', 1)] / results[('dask', top)]:.2f}"
              f"  (target >= {0.9 * top:.1f})")
        print(f"  speed-up, --jobs {top} over --jobs 1:   {results[('cli', 1)] / results[('cli', top)]:.2f}")
        for n in range(1, top + 1):
            print(f"  units/s, pmtok.dask over pmtok dataset, {n}: {results[('cli', n)] / results[('dask', n)]:.3f}")
        # Dask's share: a worker's wall time not spent inside the shard's own work, per shard (with
        # more than one worker this also counts the tail, workers idle while the last shards finish).
        per_unit = work[1] / units
        for n in range(1, top + 1):
            overhead = (results[("dask", n)] * n - work[n]) / shards
            print(f"  Dask overhead per shard, {n} worker{'s' if n > 1 else ''}: {overhead * 1e3:6.1f} ms = "
                  f"{overhead / (a.shard_size * per_unit):6.2%} of a {a.shard_size}-unit shard's work, "
                  f"{overhead / (1000 * per_unit):6.3%} of a 1000-unit (default) shard's")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
