"""Distributed dataset builds on Dask: the bytes of ``pmtok dataset``, from any number of workers.

One task per output shard: shard ``j`` holds units ``j*M ... j*M+M-1`` of the unit list, which the
client computes once (``pmtok.dataset_shards``). A task writes its shard's files under temporary
names and renames them (``pmtok.build_dataset_shard``), so a retried or duplicated task writes the
same bytes again; the client writes ``manifest.jsonl``, ``vocab.json`` and ``summary.json`` at the
end (``pmtok.finish_dataset``). Workers must see the output directory, and the inputs, at the same
paths as the client. See docs/distributed.md.

Command: ``python3 -m pmtok.dask INPUTS... --out DIR [--scheduler ADDRESS|local:N]``.

Needs dask.distributed (Debian: python3-distributed); ``import pmtok`` does not.
"""

from __future__ import annotations

import argparse
import contextlib
import ctypes
import json
import os
import sys
import time
import uuid
from typing import Callable, Iterable, Iterator, List, Optional, Sequence, Tuple, Union

import distributed

from . import _compat, _pmtok
from ._compat import _NO_VALUE
from ._pmtok import Progress
from .errors import InvalidArgumentError, PmtokError

# Shard tasks submitted ahead of the results: per worker thread, and at least.
_IN_FLIGHT_PER_THREAD = 4
_MIN_IN_FLIGHT = 8

__all__ = ["build_dataset", "local_cluster", "ShardFailedError", "Progress", "main"]


class ShardFailedError(RuntimeError):
    """A shard's task failed on every try (an output that cannot be written, workers killed while
    running it): the run stops. ``shard`` is its index, ``inputs`` its distinct input paths, ``cause``
    the last exception (``distributed.KilledWorker`` when it kept killing workers)."""

    def __init__(self, shard: int, first_unit: int, units: List[Tuple[str, int]], cause: BaseException):
        self.shard, self.cause = shard, cause
        self.inputs = list(dict.fromkeys(path for path, _ in units))
        shown = ", ".join(self.inputs[:10]) + (f" and {len(self.inputs) - 10} more" if len(self.inputs) > 10 else "")
        super().__init__(f"shard {shard} (units {first_unit}-{first_unit + len(units) - 1}) failed on every try "
                         f"({type(cause).__name__}: {cause}); its inputs: {shown}")


def _print_progress(p: Progress) -> None:
    end = "\n" if p.shards_done == p.shards_total else ""
    print("\r" + p.line(), end=end, file=sys.stderr, flush=True)


def _unfreeze_malloc() -> None:
    """Dask's nanny starts workers with MALLOC_TRIM_THRESHOLD_=65536, which also freezes glibc's mmap
    threshold at 128 KiB: every large buffer of the encoder is then a fresh mmap, faulted in page by
    page (on the dev corpus 5x the page faults, 3x the system time). Set the thresholds glibc's own
    would grow to, once per worker process."""
    global _malloc_unfrozen
    if _malloc_unfrozen or "MALLOC_TRIM_THRESHOLD_" not in os.environ or not sys.platform.startswith("linux"):
        return
    _malloc_unfrozen = True
    try:
        libc = ctypes.CDLL(None)
        libc.mallopt(_M_MMAP_THRESHOLD, 32 << 20)  # glibc's largest dynamic mmap threshold
        libc.mallopt(_M_TRIM_THRESHOLD, 64 << 20)  # twice it, as glibc keeps them
    except (OSError, AttributeError):  # not glibc
        pass


_malloc_unfrozen = False
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3  # <malloc.h>


def _build_shard(out: str, index: int, units: List[Tuple[str, int]], options: "_pmtok.DatasetOptions",
                 version: str) -> dict:
    """The task: runs on a worker."""
    _unfreeze_malloc()
    if _pmtok.__version__ != version:  # its sequences could differ from the client's (run.json's) version
        raise RuntimeError(f"this worker has pmtok {_pmtok.__version__}, the client {version}")
    return _pmtok.build_dataset_shard(out, index, units, options)


@contextlib.contextmanager
def _client_for(client: Optional["distributed.Client"], jobs: Optional[int]) -> Iterator["distributed.Client"]:
    if client is not None:
        yield client
        return
    # Processes, not threads: the encoder releases the GIL, but a crash must take one worker, not the client.
    with local_cluster(jobs or os.cpu_count() or 1) as cluster, distributed.Client(cluster) as local:
        yield local


def local_cluster(jobs: Optional[int] = None, *, n_workers: Optional[int] = _NO_VALUE) -> "distributed.LocalCluster":
    """A LocalCluster of ``jobs`` single-threaded worker processes listening on 127.0.0.1 only
    (``n_workers`` is the deprecated spelling of ``jobs``).

    Every address is given: with ``dashboard_address=None``, distributed 2022.12 still serves HTTP
    on all interfaces (the scheduler on 8787, each worker on a random port)."""
    jobs = _compat.renamed(jobs, n_workers, "local_cluster(n_workers=)", "jobs=")
    if jobs is None:
        raise TypeError("local_cluster() needs jobs")
    return distributed.LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True, host="127.0.0.1",
                                    dashboard_address="127.0.0.1:0", worker_dashboard_address="127.0.0.1:0")


def build_dataset(
    inputs: Union[str, Iterable[str]],
    out: str,
    *,
    client: Optional["distributed.Client"] = None,
    shard_size: int = 1000,
    bins: int = 128,
    engine: str = "fast",
    scheme: str = "vertexregen",
    max_faces: int = 0,
    max_tokens: int = 0,
    variants: int = 1,
    seed: int = 0,
    repair: Union[bool, str] = False,
    repair_max: float = 0.05,
    verify: bool = False,
    jobs: Optional[int] = None,
    retries: int = 2,
    progress: Union[bool, Callable[[Progress], None]] = False,
    augment: int = _NO_VALUE,
    n_workers: Optional[int] = _NO_VALUE,
) -> dict:
    """``pmtok dataset INPUTS --out OUT`` on a Dask cluster: the same files, byte for byte (but
    ``summary.json``'s ``timing``), whatever the number of workers.

    ``inputs`` are mesh files, directories and ``@list`` files, expanded on the client as the command
    does (``pmtok.expand_inputs``); ``scheme`` is the token layout ("vertexregen", "compact",
    "compact-v2" or "compact-v1").
    ``client=None`` starts a ``LocalCluster`` of ``jobs`` worker processes (default: one per core) on
    127.0.0.1. The options are ``pmtok dataset``'s (``variants`` is ``--variants``). A rerun into
    ``out`` reuses every complete shard, whether ``pmtok dataset`` or this function made it. The
    spellings before pmtok 1.0, ``augment=`` and ``n_workers=``, still work with a DeprecationWarning.

    A mesh that fails is an ``error`` line in the manifest. A task that raises is retried ``retries``
    times; a worker that dies while running it is replaced and the task rerun (up to the scheduler's
    ``distributed.scheduler.allowed-failures``). A shard still failing then raises
    :class:`ShardFailedError` naming the shard and its inputs; the shards done stay done.
    ``progress``: True prints a line (shards done/total, meshes per second, ETA) on stderr; a callable
    gets a :class:`pmtok.Progress` after each shard. Returns the summary: summary.json's object, as
    ``pmtok.build_dataset`` and ``pmtok dataset --json`` give it.
    """
    started = time.monotonic()
    variants = _compat.renamed(variants, augment, "pmtok.dask.build_dataset(augment=)", "variants=", default=1)
    jobs = _compat.renamed(jobs, n_workers, "pmtok.dask.build_dataset(n_workers=)", "jobs=")
    paths = _pmtok.expand_inputs([inputs] if isinstance(inputs, str) else list(inputs))
    options = _pmtok.DatasetOptions(bins=bins, engine=engine, max_faces=max_faces, max_tokens=max_tokens,
                                    shard_size=shard_size, variants=variants, seed=seed, repair=repair,
                                    repair_max=repair_max, verify=verify, scheme=scheme)
    out = os.path.abspath(out)  # workers may run in another directory; `out` is in no output file
    _pmtok.open_dataset(paths, out, options)
    shards = _pmtok.dataset_shards(paths, options)
    report = _print_progress if progress is True else _compat.progress_callback(progress)
    with _client_for(client, jobs) as c:
        state = Progress()
        state.shards_total, state.total = len(shards), sum(len(units) for _, units in shards)
        counting = time.monotonic()  # rates from here, not the start-up
        run = uuid.uuid4().hex[:8]  # fresh keys: a rerun never meets the tasks of a run that died
        waiting = iter(shards)
        futures = {}  # in flight: future -> (index, units)
        completed = distributed.as_completed()

        def submit_more():
            # A window of tasks, not the whole unit list: the scheduler holds a few shards per thread
            # (10M inputs would be gigabytes there), and workers that join later still get work.
            threads = sum(w["nthreads"] for w in c.scheduler_info()["workers"].values())
            while len(futures) < max(_MIN_IN_FLIGHT, _IN_FLIGHT_PER_THREAD * threads):
                index, units = next(waiting, (None, None))
                if index is None:
                    return
                future = c.submit(_build_shard, out, index, units, options, _pmtok.__version__,
                                  key=f"pmtok-shard-{index:05d}-{run}", retries=retries)
                futures[future] = (index, units)
                completed.add(future)

        try:
            submit_more()
            for future in completed:
                index, units = futures.pop(future)
                if future.status in ("error", "cancelled"):
                    cause = future.exception() if future.status == "error" else RuntimeError(f"the task was {future.status}")
                    raise ShardFailedError(index, index * shard_size, units, cause)
                # "lost": the worker died after finishing the shard (another shard killed it); the
                # scheduler recomputes what a client still holds, and result() waits for that.
                try:
                    shard = future.result()
                except Exception as e:
                    raise ShardFailedError(index, index * shard_size, units, e) from e
                future.release()
                submit_more()
                state.shards_done += 1
                state.done += shard["units"]
                state.rejected += shard["status"].get("rejected", 0)
                state.errors += shard["status"].get("error", 0)
                state.work_seconds += shard["timing"]["seconds"]
                if shard["timing"]["shards_reused"]:
                    state.shards_reused += 1
                else:
                    state.built += shard["units"]
                state.seconds = time.monotonic() - counting
                if report:
                    report(state)
        except BaseException:
            # KeyboardInterrupt, a failed shard: nothing more is started; complete shards stay for a rerun.
            c.cancel(list(futures))
            if report is _print_progress:
                print(file=sys.stderr)  # end the progress line
            raise
    return _pmtok.finish_dataset(paths, out, options, seconds=time.monotonic() - started,
                                 shards_reused=state.shards_reused)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python3 -m pmtok.dask``; exit codes as ``pmtok dataset``'s (0, 2 with error lines, 4 when a
    verification failed; 2 when a shard failed)."""
    ap = argparse.ArgumentParser(prog="python3 -m pmtok.dask",
                                 description="pmtok dataset on a Dask cluster: the same bytes (docs/distributed.md)")
    ap.add_argument("inputs", nargs="+", help="Mesh files, directories (searched recursively) or @list files")
    ap.add_argument("-o", "--out", required=True, help="Output directory, shared with the workers (a rerun resumes)")
    ap.add_argument("--scheduler", default="local",
                    help="ADDRESS of a running dask scheduler (tcp://host:8786), or local:N for N local worker "
                         "processes (default: local, one per core)")
    ap.add_argument("--shard-size", type=int, default=1000, help="Meshes (input x variant) per shard and task (default 1000)")
    ap.add_argument("--bins", type=int, default=128, help="Quantization bins per axis (default 128)")
    ap.add_argument("--engine", choices=["fast", "cgal", "reference"], default="fast", help="Simplification engine (default fast)")
    ap.add_argument("--scheme", choices=["vertexregen", "compact", "compact-v1", "compact-v2"], default="vertexregen",
                    help="Token scheme (default vertexregen; docs/format.md)")
    ap.add_argument("--max-faces", type=int, default=0, help="Skip inputs with more faces (0: no limit)")
    ap.add_argument("--max-tokens", type=int, default=0, help="Truncate sequences to this length (0: no limit)")
    ap.add_argument("--variants", type=int, default=None, help="Variants per input; variant 0 is the original (default 1)")
    ap.add_argument("--augment", type=int, default=None, help=argparse.SUPPRESS)  # --variants before pmtok 1.0
    ap.add_argument("--seed", type=int, default=0, help="Augmentation seed (default 0)")
    ap.add_argument("--repair", nargs="?", const="cut", default=False, choices=["cut", "remove"],
                    help="Repair meshes cleaning rejects: cut (the default) or remove, as pmtok dataset --repair")
    ap.add_argument("--repair-max", type=float, default=0.05, help="Largest share of faces a repair may remove")
    ap.add_argument("--verify", action="store_true", help="Decode every sequence and check it before writing")
    ap.add_argument("--retries", type=int, default=2, help="Retries of a shard whose task raised (default 2)")
    ap.add_argument("--json", action="store_true", help="Print the summary as one JSON object")
    a = ap.parse_args(argv)
    if a.augment is not None:
        if a.variants is not None:
            ap.error("--augment is the deprecated spelling of --variants: give one")
        print("python3 -m pmtok.dask: warning: --augment is deprecated; use --variants", file=sys.stderr)
        a.variants = a.augment
    variants = 1 if a.variants is None else a.variants

    client, jobs = None, None
    if a.scheduler == "local" or a.scheduler.startswith("local:"):
        count = a.scheduler.partition(":")[2]
        if count and (not count.isdigit() or int(count) < 1):
            ap.error(f"--scheduler local:N wants N >= 1, got '{a.scheduler}'")
        jobs = int(count) if count else None
    else:
        try:
            client = distributed.Client(a.scheduler, timeout=30)
        except OSError as e:
            print(f"pmtok.dask: cannot reach the scheduler {a.scheduler}: {e}", file=sys.stderr)
            return 2
    try:
        s = build_dataset(a.inputs, a.out, client=client, shard_size=a.shard_size, bins=a.bins, engine=a.engine,
                          scheme=a.scheme, max_faces=a.max_faces, max_tokens=a.max_tokens, variants=variants, seed=a.seed,
                          repair=a.repair, repair_max=a.repair_max, verify=a.verify, jobs=jobs,
                          retries=a.retries, progress=not a.json)
    except (ShardFailedError, PmtokError) as e:
        print(f"pmtok.dask: {e}", file=sys.stderr)
        return 1 if isinstance(e, InvalidArgumentError) else 2
    finally:
        if client is not None:
            client.close()
    if a.json:
        print(json.dumps(s, indent=2))  # summary.json's object, as pmtok dataset --json prints it
    else:
        sys.stdout.write(_pmtok.dataset_summary_text(s, a.out))
    if s["reasons"].get("verify_failed"):
        return 4
    return 2 if s["status"].get("error") else 0


if __name__ == "__main__":
    # Through the package's module, not __main__: the workers unpickle the task as pmtok.dask._build_shard.
    from pmtok.dask import main as _main

    sys.exit(_main())
