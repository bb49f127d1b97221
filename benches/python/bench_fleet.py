#!/usr/bin/env python3
"""Fleet throughput: aircraft-steps per second against fleet size, threads and CCD.

Run it in an environment where pfc is installed (``pip install .``)::

    python benches/python/bench_fleet.py [--sizes 64,256,1024,4096] [--calls 40] [--repeats 3]

Every configuration is trimmed at 50 m/s, 1000 m, warmed up with a few calls, then timed over
``--calls`` calls of ``fleet.step(controls)``; the best of ``--repeats`` samples is printed (the
least disturbed by other processes). It prints a markdown table and never fails on a timing.
"""

from __future__ import annotations

import argparse
import gc
import os
import time

import pfc


def measure(n: int, threads: int | None, ccd: bool, calls: int, repeats: int) -> float:
    fleet = pfc.Fleet("trainer", n=n, threads=threads, ccd=ccd)
    fleet.trim(airspeed=50.0, altitude=1000.0)
    controls = fleet.controls.copy()
    step = fleet.step
    for _ in range(3):
        step(controls)
    best = 0.0
    gc.disable()
    try:
        for _ in range(repeats):
            t0 = time.perf_counter()
            for _ in range(calls):
                step(controls)
            best = max(best, n * calls / (time.perf_counter() - t0))
    finally:
        gc.enable()
    return best


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", default="64,256,1024,4096", help="fleet sizes, comma-separated")
    p.add_argument("--calls", type=int, default=40, help="fleet.step calls per sample")
    p.add_argument("--repeats", type=int, default=3, help="samples; the best is reported")
    args = p.parse_args()
    cores = os.cpu_count() or 1
    print(f"pfc {pfc.__version__}, {cores} cores, loadavg {os.getloadavg()[0]:.2f}\n")
    print("| n | threads | ccd | aircraft-steps/s |")
    print("| ---: | ---: | --- | ---: |")
    for n in (int(s) for s in args.sizes.split(",")):
        for threads in sorted({1, cores}):
            for ccd in (True, False):
                rate = measure(n, threads, ccd, args.calls, args.repeats)
                print(f"| {n} | {threads} | {ccd} | {rate:,.0f} |", flush=True)


if __name__ == "__main__":
    main()
