#!/usr/bin/env python3
"""RayFleet against the local Fleet on one machine: what Ray costs per call.

Run it where pfc is installed with the ``ray`` extra (``make install-dev`` does)::

    .venv/bin/python benches/python/bench_ray.py [--n 2048] [--steps 12] [--calls 40] [--repeats 3]

In one run, on a local Ray it starts with as many CPUs as the machine has:

1. ``pfc.Fleet(n, threads=2)``: every aircraft in this process, on 2 threads;
2. ``pfc.ray.RayFleet(n, workers=2, threads=1)``: two actors of n/2 aircraft, one thread each;
3. the per-call overhead alone: ``RayFleet(128, workers=2)`` stepping 1 step per call, beside a
   local ``Fleet(128, threads=2)`` doing the same (so the physics is almost nothing).

Each is trimmed at 50 m/s, 1000 m, warmed up, then timed over ``--calls`` calls of
``step(controls, n=steps)``; the best of ``--repeats`` samples is printed (the least disturbed by
the other processes of a shared machine). It prints a markdown table and the load average, and
never fails on a timing. Beside the wall time it gives the driver's own CPU time per call
(``time.process_time``): a local Fleet's includes its threads' physics, a RayFleet's is only
the driver's side of Ray (slicing, submitting, deserialising, concatenating). Callgrind's
instruction counts, which the other benches give, do not fit here: a RayFleet call runs in six or
more processes that wait on each other's sockets. Checkpoints are off in the timed runs (``checkpoint_every`` past the
end); one more row times a checkpoint of every shard.
"""

from __future__ import annotations

import argparse
import gc
import os
import time
from typing import Any

import numpy as np
import ray

import pfc
from pfc.ray import RayFleet

#: checkpoint_every for the timed runs: more steps than any run makes, so none is taken.
NO_CHECKPOINT = 10**12


#: The driver's own CPU seconds per call in the last ``best_rate`` (process_time: this process
#: only, so not the actors' work, and much less moved by the machine's load than wall time).
DRIVER_CPU: list[float] = []


def best_rate(fleet: Any, calls: int, steps: int, repeats: int) -> float:
    """Best seconds per call of ``fleet.step(controls, n=steps)`` over ``repeats`` samples."""
    fleet.trim(airspeed=50.0, altitude=1000.0)
    controls = np.asarray(fleet.controls).copy()
    for _ in range(3):
        fleet.step(controls, n=steps)
    best = float("inf")
    cpu = float("inf")
    gc.disable()
    try:
        for _ in range(repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            for _ in range(calls):
                fleet.step(controls, n=steps)
            best = min(best, (time.perf_counter() - t0) / calls)
            cpu = min(cpu, (time.process_time() - c0) / calls)
    finally:
        gc.enable()
    DRIVER_CPU.append(cpu)
    return best


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=2048, help="aircraft")
    p.add_argument("--steps", type=int, default=12, help="physics steps per call")
    p.add_argument("--calls", type=int, default=40, help="calls per sample")
    p.add_argument("--repeats", type=int, default=3, help="samples; the best is reported")
    args = p.parse_args()
    cores = os.cpu_count() or 1
    ray.init(num_cpus=cores, include_dashboard=False)
    load0 = os.getloadavg()
    print(f"pfc {pfc.__version__}, ray {ray.__version__}, {cores} cores, loadavg {load0[0]:.2f}")
    rows = []
    n, steps = args.n, args.steps

    local = best_rate(pfc.Fleet("trainer", n, threads=2), args.calls, steps, args.repeats)
    with RayFleet("trainer", n, workers=2, threads=1, checkpoint_every=NO_CHECKPOINT) as rf:
        remote = best_rate(rf, args.calls, steps, args.repeats)
        t0 = time.perf_counter()
        rf._checkpoint()  # noqa: SLF001 - the bench times the private step it cannot reach
        rf.step(n=1)  # confirms the checkpoint: it waits for it
        ckpt_s = time.perf_counter() - t0
        ckpt_bytes = rf.checkpoint_bytes
    small_local = best_rate(pfc.Fleet("trainer", 128, threads=2), args.calls * 5, 1, args.repeats)
    with RayFleet("trainer", 128, workers=2, threads=1, checkpoint_every=NO_CHECKPOINT) as rf:
        small_remote = best_rate(rf, args.calls * 5, 1, args.repeats)

    def rate(s: float, aircraft: int, k: int) -> str:
        return f"{aircraft * k / s / 1e6:.3f} M"

    rows.append((f"Fleet({n}, threads=2), {steps} steps/call", local, rate(local, n, steps)))
    rows.append(
        (f"RayFleet({n}, workers=2, 1 thread each), {steps} steps/call", remote, rate(remote, n, steps))
    )
    rows.append(("Fleet(128, threads=2), 1 step/call", small_local, rate(small_local, 128, 1)))
    rows.append(("RayFleet(128, workers=2), 1 step/call", small_remote, rate(small_remote, 128, 1)))
    print("\n| run | ms per call | aircraft-steps/s | driver CPU ms per call |\n|---|---|---|---|")
    for (name, s, r), cpu in zip(rows, DRIVER_CPU):
        print(f"| {name} | {s * 1e3:.2f} | {r} | {cpu * 1e3:.2f} |")
    print(
        f"\nRay / local, {n} aircraft: {remote / local:.3f} (cost {100 * (remote / local - 1):+.1f} %; "
        f"goal <= +20 %)"
    )
    print(f"per-call overhead at {n}: {(remote - local) * 1e3:.2f} ms")
    print(f"per-call overhead alone (128 aircraft, 1 step): {(small_remote - small_local) * 1e3:.2f} ms")
    print(f"checkpoint of every shard ({n} aircraft): {ckpt_bytes} bytes, {ckpt_s * 1e3:.1f} ms")
    print(f"loadavg at the end {os.getloadavg()[0]:.2f}")
    ray.shutdown()


if __name__ == "__main__":
    main()
