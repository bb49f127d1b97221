#!/usr/bin/env python3
"""What a rerun recording costs: the scripted flight with and without a ``pfc.replay.Recorder``.

Run it where pfc is installed with the ``viz`` extra (``make install-dev``)::

    python benches/python/bench_replay.py [--seconds 180] [--repeats 5]

Each sample flies ``--seconds`` of ``pfc fly``'s mission from the runway (``pfc.cli.fly``:
``pfc.Pilot`` flies every step, then ``sim.step()``, with its samples at 10 Hz), once bare and
once recording every ``K``-th step to a ``.rrd`` file in a scratch folder, as
``pfc fly --rerun`` does (the recorder's creation and ``close()`` included). It prints the median
wall time of each and the ratio to the bare flight; the target for K = 4 is at most 2x
(docs/benchmarks.md). It never fails on a timing.

``--only bare|K`` runs one configuration once, for an instruction count that does not depend on
the load::

    valgrind --tool=callgrind --callgrind-out-file=/dev/null python bench_replay.py --only 4

(the difference between two ``--seconds`` gives the cost per step without the start-up).
"""

from __future__ import annotations

import argparse
import gc
import os
import statistics
import tempfile
import time
from pathlib import Path

import pfc
import pfc.cli


def fly(seconds: float, every: int | None, folder: Path) -> float:
    """Wall time of one ``pfc fly`` flight (``pfc.cli.fly``: the pilot, the steps, its samples
    at 10 Hz and its table, printed nowhere), s; recorded every ``every`` steps unless None."""
    recorder = None
    if every is not None:
        from pfc.replay import Recorder

        def recorder(sim: pfc.Sim) -> Recorder:
            return Recorder(sim, folder / "bench.rrd", every=every)

    t0 = time.perf_counter()
    pfc.cli.fly("trainer", seconds, echo=lambda _line: None, progress=False, recorder=recorder)
    return time.perf_counter() - t0


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seconds", type=float, default=180.0, help="simulated seconds per flight")
    p.add_argument("--repeats", type=int, default=5, help="samples; the median is reported")
    p.add_argument("--every", default="4,1", help="recording periods K to measure, in steps")
    p.add_argument("--only", help="fly one configuration once (bare, or a K) and exit")
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        if args.only is not None:
            fly(args.seconds, None if args.only == "bare" else int(args.only), folder)
            return
        import rerun

        print(
            f"pfc {pfc.__version__}, rerun-sdk {rerun.__version__}, {os.cpu_count()} cores, "
            f"loadavg {os.getloadavg()[0]:.2f}; {args.seconds:g} s of flight "
            f"({round(args.seconds * 120)} steps), median of {args.repeats}\n"
        )
        fly(2.0, None, folder)  # warm-up: imports, first allocations
        fly(2.0, 4, folder)
        configs: list[int | None] = [None] + [int(k) for k in args.every.split(",")]
        samples: dict[int | None, list[float]] = {c: [] for c in configs}
        gc.disable()
        try:
            for _ in range(args.repeats):
                for c in configs:  # interleaved, so that a load change hits all alike
                    samples[c].append(fly(args.seconds, c, folder))
        finally:
            gc.enable()
        bare = statistics.median(samples[None])
        steps = round(args.seconds * 120)
        print("| run | wall time, s | µs per step | × the bare flight |")
        print("|---|---|---|---|")
        for c in configs:
            t = statistics.median(samples[c])
            name = "flight alone" if c is None else f"recorded every {c} steps"
            print(f"| {name} | {t:.3f} | {1e6 * t / steps:.1f} | {t / bare:.2f} |")


if __name__ == "__main__":
    main()
