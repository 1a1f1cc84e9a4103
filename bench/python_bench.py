"""Benchmarks of the Python module (never a test): its overhead against the C++ call it wraps, the
BatchDecoder's step time per row, and encoding throughput with threads.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--corpus DIR] [--quick]

Each figure is the median of repeated runs in this one process, printed with its ratio to its peer.
"""

import argparse
import concurrent.futures
import pathlib
import statistics
import sys
import time

import numpy as np

import pmtok

ROOT = pathlib.Path(__file__).resolve().parents[1]


def torus(major, minor, R=1.0, r=0.35):
    u, v = np.meshgrid(np.arange(major), np.arange(minor), indexing="ij")
    th, ph = 2 * np.pi * u.ravel() / major, 2 * np.pi * v.ravel() / minor
    vertices = np.stack([(R + r * np.cos(ph)) * np.cos(th), r * np.sin(ph), (R + r * np.cos(ph)) * np.sin(th)], 1)
    i, j = np.meshgrid(np.arange(major), np.arange(minor), indexing="ij")
    a = (i * minor + j).ravel()
    b = (((i + 1) % major) * minor + j).ravel()
    c = (((i + 1) % major) * minor + (j + 1) % minor).ravel()
    d = (i * minor + (j + 1) % minor).ravel()
    faces = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return vertices, faces


def median_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def overhead(repeat):
    print("Python overhead of pmtok.encode against the C++ encode it wraps (result.times: prepare + simplify +"
          " serialize, timed inside C++)")
    print(f"{'mesh':>22} {'faces':>7} {'python ms':>10} {'c++ ms':>8} {'overhead':>9}")
    for name, (v, f), bins in (("torus 25x10", torus(25, 10), 128), ("torus 250x100", torus(250, 100), 1024)):
        walls, inner = [], []
        for _ in range(repeat):
            t = time.perf_counter()
            r = pmtok.encode(v, f, bins=bins)
            walls.append(time.perf_counter() - t)
            inner.append(r.times["prepare"] + r.times["simplify"] + r.times["serialize"])
        w, c = statistics.median(walls), statistics.median(inner)
        print(f"{name:>22} {len(f):>7} {w * 1e3:>10.3f} {c * 1e3:>8.3f} {100 * (w - c) / c:>8.1f}%")


def batch_steps(repeat):
    print("\nBatchDecoder.step with the mask filled, per row, replaying the bunny's sequence in every row")
    print(f"{'bins':>5} {'B':>4} {'us/step':>9} {'ns/row':>8} {'vs B=1':>7}")
    for bins in (128, 1024):
        tokens = pmtok.encode_file(str(ROOT / "data" / "bunny.obj"), bins=bins).tokens.astype(np.int64)
        base = None
        for rows in (1, 16, 64):
            batch = pmtok.BatchDecoder(rows, bins)
            mask = np.zeros((rows, batch.vocab_size), dtype=bool)
            columns = [np.full(rows, t) for t in tokens[:2000]]

            def run():
                batch.reset()
                for col in columns:
                    batch.step(col, mask)

            per_step = median_time(run, repeat) / len(columns)
            per_row = per_step / rows
            base = base or per_row
            print(f"{bins:>5} {rows:>4} {per_step * 1e6:>9.2f} {per_row * 1e9:>8.0f} {per_row / base:>6.2f}x")


def throughput(corpus, repeat):
    paths = sorted(str(p) for p in pathlib.Path(corpus).rglob("*.obj")) if corpus else []
    if not paths:
        paths = [str(ROOT / "data" / "bunny.obj")] * 20
        where = "data/bunny.obj x 20"
    else:
        where = f"{len(paths)} meshes of {corpus}"

    def encode(p):
        try:
            return len(pmtok.encode_file(p).tokens)
        except pmtok.PmtokError:
            return 0

    print(f"\nEncode throughput with Python threads ({where})")
    rates = {}
    for threads in (1, 2):
        def run():
            with concurrent.futures.ThreadPoolExecutor(threads) as pool:
                list(pool.map(encode, paths))
        rates[threads] = len(paths) / median_time(run, repeat)
        print(f"{threads} thread(s): {rates[threads]:8.1f} meshes/s  ({rates[threads] / rates[1]:.2f}x one thread)")


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--corpus", default=str(ROOT.parent / "shared" / "corpus" / "dev"))
    ap.add_argument("--quick", action="store_true", help="one repetition each (a smoke run)")
    args = ap.parse_args()
    repeat = 1 if args.quick else 7
    print(f"pmtok {pmtok.__version__}, Python {sys.version.split()[0]}, numpy {np.__version__}")
    overhead(repeat)
    batch_steps(1 if args.quick else 5)
    throughput(args.corpus if pathlib.Path(args.corpus).is_dir() else None, 1 if args.quick else 3)


if __name__ == "__main__":
    main()
