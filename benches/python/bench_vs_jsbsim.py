#!/usr/bin/env python3
"""Side-by-side throughput benchmark: pfc (Python wheel) versus JSBSim.

What is compared
----------------
Both simulators are driven from the same CPython interpreter, in the same run,
at the same fixed time step (dt = 1/120 s), in trimmed level cruise:

* **JSBSim** (PyPI package ``jsbsim``): the ``c172p`` model that ships inside
  the wheel, started at 3000 ft / 100 KCAS with the engine running and trimmed
  with ``simulation/do_simple_trim``. One ``fdm.run()`` call = one step.
* **pfc, single aircraft**: ``pfc.Sim("trainer", dt=1/120)`` trimmed at
  50 m/s / 1000 m. Measured two ways:

  - a Python loop of ``sim.step()`` calls, one step per call. This is the
    like-for-like comparison with a Python loop of ``fdm.run()`` calls: both
    pay one Python -> native call per step;
  - ``sim.step(n=N)``: N steps in one call (no per-step Python overhead),
    reported for information.
* **pfc, fleet**: ``pfc.Fleet("trainer", n=1024, dt=1/120)``; every
  ``fleet.step(controls)`` call advances all aircraft by one step, so the
  figure reported is aircraft-steps per second = n * calls / time.

Method
------
Each measurement is preceded by an untimed warm-up, then repeated
``--repeats`` times; the median is the headline figure (all samples are kept in
the JSON output). Timing uses ``time.perf_counter``; the cyclic garbage
collector is disabled inside timed regions (as ``timeit`` does), identically
for both simulators, and bound methods are hoisted out of the loops for both.
Simulation state carries on from one repeat to the next (nothing is reset
between repeats), and the altitude at the start and end of each measurement is
printed so that a run which diverged from level flight is visible.

Ratios reported (targets are goals, not assertions; the script never fails on
timing):

1. pfc ``sim.step()`` Python-loop steps/s / JSBSim steps/s   (target >= 2x)
2. pfc Fleet aircraft-steps/s / JSBSim steps/s                (target >= 20x)

Bootstrap
---------
Run with any Python 3 (``python3 benches/python/bench_vs_jsbsim.py``). The
outer invocation creates a virtual environment (default
``<repo>/target/bench-venv``), installs ``jsbsim`` and ``numpy`` and builds and
installs pfc from the repository root with ``pip install <repo>``, then
re-executes this script inside the venv with ``--inner``. ``--skip-install``
reuses an existing venv as is; ``--no-pfc`` measures JSBSim only.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Callable

SCRIPT = Path(__file__).resolve()
REPO_ROOT = SCRIPT.parents[2]
DEFAULT_VENV = REPO_ROOT / "target" / "bench-venv"

DT = 1.0 / 120.0
FT_TO_M = 0.3048
KTS_TO_KMH = 1.852

# JSBSim initial condition: level cruise for the bundled Cessna 172P.
JSB_MODEL = "c172p"
JSB_ALT_FT = 3000.0
JSB_VC_KTS = 100.0

# pfc initial condition, as defined by the pfc Python API.
PFC_AIRCRAFT = "trainer"
PFC_AIRSPEED_MS = 50.0
PFC_ALT_M = 1000.0

TARGET_SINGLE = 2.0
TARGET_FLEET = 20.0

# An altitude excursion beyond this over one measurement is flagged as
# "not level" (it is reported, never fatal).
LEVEL_TOLERANCE_M = 30.0


# --------------------------------------------------------------------------
# Bootstrap (outer process): venv, installs, re-exec.
# --------------------------------------------------------------------------


def venv_python(venv_dir: Path) -> Path:
    # Deliberately not .resolve()d: resolving the symlink would point at the
    # base interpreter and silently leave the venv.
    if os.name == "nt":
        return venv_dir / "Scripts" / "python.exe"
    return venv_dir / "bin" / "python"


def run_checked(cmd: list[str]) -> None:
    print("+ " + " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)


def bootstrap(args: argparse.Namespace, forwarded: list[str]) -> None:
    venv_dir = Path(args.venv).absolute()
    python = venv_python(venv_dir)

    if args.skip_install:
        if not python.exists():
            sys.exit(
                f"error: --skip-install given but no venv at {venv_dir} "
                f"({python} missing); run once without --skip-install"
            )
    else:
        if not python.exists():
            run_checked([sys.executable, "-m", "venv", str(venv_dir)])
        pip = [str(python), "-m", "pip", "install", "--disable-pip-version-check"]
        run_checked(pip + ["jsbsim", "numpy"])
        if not args.no_pfc:
            # A local directory is always rebuilt and reinstalled by pip, so
            # the benchmark measures the tree as it is now.
            run_checked(pip + [str(args.pfc_source)])

    sys.stdout.flush()
    sys.stderr.flush()
    argv = [str(python), str(SCRIPT), "--inner", *forwarded]
    os.execv(str(python), argv)


# --------------------------------------------------------------------------
# Timing helpers.
# --------------------------------------------------------------------------


def timed(fn: Callable[[], None]) -> float:
    """Wall time of one call of ``fn`` with the cyclic GC paused."""
    gc_was_enabled = gc.isenabled()
    gc.collect()
    gc.disable()
    try:
        t0 = time.perf_counter()
        fn()
        return time.perf_counter() - t0
    finally:
        if gc_was_enabled:
            gc.enable()


def summarize(samples: list[float], unit: str) -> dict[str, Any]:
    return {
        "unit": unit,
        "median": statistics.median(samples),
        "min": min(samples),
        "max": max(samples),
        "samples": samples,
    }


def fmt_rate(x: float) -> str:
    return f"{x:,.0f}"


# --------------------------------------------------------------------------
# JSBSim half.
# --------------------------------------------------------------------------


def setup_jsbsim() -> tuple[Any, dict[str, Any]]:
    import jsbsim

    # Silence the banner and the model-loading dump. Must happen before the
    # FGFDMExec is constructed (it copies the level at construction).
    jsbsim.FGJSBBase().debug_lvl = 0

    fdm = jsbsim.FGFDMExec(None)  # None -> aircraft data bundled in the wheel
    fdm.set_debug_level(0)
    if not fdm.load_model(JSB_MODEL):
        raise RuntimeError(
            f"JSBSim could not load '{JSB_MODEL}' from {fdm.get_root_dir()}"
        )
    fdm.set_dt(DT)

    fdm["ic/h-sl-ft"] = JSB_ALT_FT
    fdm["ic/vc-kts"] = JSB_VC_KTS
    fdm["ic/psi-true-deg"] = 0.0
    fdm["ic/gamma-deg"] = 0.0
    if not fdm.run_ic():
        raise RuntimeError("JSBSim run_ic() failed")

    # Engine on: -1 starts all engines. Mixture rich, both magnetos.
    fdm["fcs/mixture-cmd-norm"] = 1.0
    fdm["propulsion/magneto_cmd"] = 3
    fdm["propulsion/set-running"] = -1

    trim: dict[str, Any] = {"ok": True, "error": None}
    try:
        fdm["simulation/do_simple_trim"] = 1  # 1 = full trim
    except Exception as exc:  # jsbsim.TrimFailureError on failure
        trim = {"ok": False, "error": f"{type(exc).__name__}: {exc}"}
        # Untrimmed fallback: a plausible cruise power setting.
        fdm["fcs/throttle-cmd-norm"] = 0.7

    trim.update(
        throttle=fdm["fcs/throttle-cmd-norm"],
        pitch_trim=fdm["fcs/pitch-trim-cmd-norm"],
        elevator_deg=fdm["fcs/elevator-pos-deg"],
        theta_deg=fdm["attitude/theta-deg"],
    )
    return fdm, trim


def jsb_state(fdm: Any) -> dict[str, float]:
    return {
        "altitude_m": fdm["position/h-sl-ft"] * FT_TO_M,
        "airspeed_kmh": fdm["velocities/vc-kts"] * KTS_TO_KMH,
        "engine_rpm": fdm["propulsion/engine/engine-rpm"],
        "sim_time_s": fdm["simulation/sim-time-sec"],
    }


def bench_jsbsim(args: argparse.Namespace) -> dict[str, Any]:
    import jsbsim

    fdm, trim = setup_jsbsim()
    run = fdm.run
    n = args.steps

    def loop(count: int) -> None:
        for _ in range(count):
            run()

    start = jsb_state(fdm)
    loop(args.warmup)
    samples = [n / timed(lambda: loop(n)) for _ in range(args.repeats)]
    end = jsb_state(fdm)

    result = {
        "name": f"JSBSim {JSB_MODEL} fdm.run() Python loop",
        "jsbsim_version": jsbsim.__version__,
        "root_dir": fdm.get_root_dir(),
        "initial_conditions": {
            "ic/h-sl-ft": JSB_ALT_FT,
            "ic/vc-kts": JSB_VC_KTS,
            "dt": DT,
        },
        "trim": trim,
        "start": start,
        "end": end,
        "level": level_ok(start["altitude_m"], end["altitude_m"]),
        "engine_running": bool(fdm["propulsion/engine/set-running"])
        and end["engine_rpm"] > 1000.0,
        **summarize(samples, "steps/s"),
    }
    return result


# --------------------------------------------------------------------------
# pfc half.
# --------------------------------------------------------------------------


def import_pfc() -> Any:
    try:
        import pfc
    except ImportError as exc:
        sys.exit(
            f"error: `import pfc` failed ({exc}).\n"
            f"  interpreter: {sys.executable}\n"
            "  Run without --skip-install so the script builds and installs pfc "
            "from the repository (`pip install <repo>`), or pass --no-pfc to "
            "measure JSBSim only."
        )
    return pfc


def pfc_state(sim: Any) -> dict[str, float]:
    sig = sim.signals
    return {
        "altitude_m": float(sig["altitude"]),
        "airspeed_kmh": float(sig["airspeed"]),
    }


def numeric_items(mapping: dict[str, Any]) -> dict[str, float]:
    """The entries of ``mapping`` that convert to float (numpy scalars too)."""
    out: dict[str, float] = {}
    for key, value in mapping.items():
        try:
            out[str(key)] = float(value)
        except (TypeError, ValueError):
            pass
    return out


def level_ok(alt_start_m: float, alt_end_m: float) -> bool:
    return abs(alt_end_m - alt_start_m) <= LEVEL_TOLERANCE_M


def bench_pfc_single(pfc: Any, args: argparse.Namespace) -> dict[str, Any]:
    n = args.steps
    sim = pfc.Sim(PFC_AIRCRAFT, dt=DT)

    # (a) Python loop, one step per call: like-for-like with fdm.run().
    trim = dict(sim.trim(airspeed=PFC_AIRSPEED_MS, altitude=PFC_ALT_M))
    step = sim.step

    def loop(count: int) -> None:
        for _ in range(count):
            step()

    # Each sample starts from the trim again: 5 x 20 000 steps in one go is 14 min of flight,
    # long enough for the trimmed trainer's slow spiral mode to take it off the trim (and, past
    # about 400 s, off the 40 km ground), which is not what is being timed.
    def sample(run: Callable[[int], None]) -> float:
        sim.trim(airspeed=PFC_AIRSPEED_MS, altitude=PFC_ALT_M)
        run(args.warmup)
        return n / timed(lambda: run(n))

    start = pfc_state(sim)
    loop_samples = [sample(loop) for _ in range(args.repeats)]
    end = pfc_state(sim)
    loop_result = {
        "name": f"pfc {PFC_AIRCRAFT} sim.step() Python loop",
        "trim": numeric_items(trim),
        "start": start,
        "end": end,
        "level": level_ok(start["altitude_m"], end["altitude_m"]),
        **summarize(loop_samples, "steps/s"),
    }

    # (b) N steps in one call: no per-step Python overhead. Re-trimmed so it
    # starts from the same state as (a).
    sim.trim(airspeed=PFC_AIRSPEED_MS, altitude=PFC_ALT_M)
    start = pfc_state(sim)

    def batch(count: int) -> None:
        if count:
            sim.step(n=count)

    batch_samples = [sample(batch) for _ in range(args.repeats)]
    end = pfc_state(sim)
    batch_result = {
        "name": f"pfc {PFC_AIRCRAFT} sim.step(n={n}) one call",
        "start": start,
        "end": end,
        "level": level_ok(start["altitude_m"], end["altitude_m"]),
        **summarize(batch_samples, "steps/s"),
    }
    return {"loop": loop_result, "batch": batch_result}


def fleet_altitude(fleet: Any) -> float | None:
    """Mean fleet altitude if the Fleet exposes signals; None otherwise."""
    try:
        import numpy as np

        sig = getattr(fleet, "signals", None)
        if sig is None or "altitude" not in sig:
            return None
        return float(np.mean(np.asarray(sig["altitude"], dtype=np.float64)))
    except Exception:
        return None


def bench_pfc_fleet(pfc: Any, args: argparse.Namespace) -> dict[str, Any]:
    import numpy as np

    size = args.fleet_size
    calls = args.fleet_calls
    fleet = pfc.Fleet(PFC_AIRCRAFT, n=size, dt=DT)
    fleet.trim(airspeed=PFC_AIRSPEED_MS, altitude=PFC_ALT_M)
    controls = np.ascontiguousarray(fleet.controls, dtype=np.float32)
    columns = len(pfc.CONTROL_COLUMNS)
    if controls.shape != (size, columns):
        raise RuntimeError(
            f"fleet.controls has shape {controls.shape}, expected ({size}, {columns})"
        )
    step = fleet.step

    def loop(count: int) -> None:
        for _ in range(count):
            step(controls)

    alt_start = fleet_altitude(fleet)
    loop(args.fleet_warmup)
    samples = [size * calls / timed(lambda: loop(calls)) for _ in range(args.repeats)]
    alt_end = fleet_altitude(fleet)
    return {
        "name": f"pfc Fleet n={size} fleet.step(controls)",
        "fleet_size": size,
        "calls": calls,
        "mean_altitude_start_m": alt_start,
        "mean_altitude_end_m": alt_end,
        "level": (
            level_ok(alt_start, alt_end)
            if alt_start is not None and alt_end is not None
            else None
        ),
        **summarize(samples, "aircraft-steps/s"),
    }


# --------------------------------------------------------------------------
# Reporting.
# --------------------------------------------------------------------------


def machine_info() -> dict[str, Any]:
    from importlib import metadata

    def version(dist: str) -> str | None:
        try:
            return metadata.version(dist)
        except metadata.PackageNotFoundError:
            return None

    return {
        "cpu_count": os.cpu_count(),
        "platform": platform.platform(),
        "machine": platform.machine(),
        "processor": platform.processor() or None,
        "python": platform.python_version(),
        "python_implementation": platform.python_implementation(),
        "jsbsim_version": version("jsbsim"),
        "numpy_version": version("numpy"),
        "pfc_version": version("pfc"),
        "rayon_num_threads": os.environ.get("RAYON_NUM_THREADS"),
        # A busy machine (e.g. a concurrent cargo build) skews every figure.
        "loadavg_1m_at_start": (
            round(os.getloadavg()[0], 2) if hasattr(os, "getloadavg") else None
        ),
    }


def print_state(label: str, start: dict[str, float], end: dict[str, float]) -> None:
    dh = end["altitude_m"] - start["altitude_m"]
    print(
        f"  {label}: altitude {start['altitude_m']:.1f} m -> {end['altitude_m']:.1f} m "
        f"(dh {dh:+.2f} m), airspeed {start['airspeed_kmh']:.1f} -> "
        f"{end['airspeed_kmh']:.1f} km/h"
    )


def markdown_table(results: dict[str, Any]) -> str:
    jsb = results["jsbsim"]
    base = jsb["median"]
    rows = [
        "| measurement | median | unit | ratio vs JSBSim | target |",
        "| --- | ---: | --- | ---: | --- |",
        f"| {jsb['name']} | {fmt_rate(base)} | {jsb['unit']} | 1.00x | - |",
    ]
    pfc_res = results.get("pfc")
    if pfc_res:
        ratios = results["ratios"]
        loop = pfc_res["loop"]
        batch = pfc_res["batch"]
        fleet = pfc_res["fleet"]
        rows += [
            f"| {loop['name']} | {fmt_rate(loop['median'])} | {loop['unit']} "
            f"| {ratios['single_loop']:.2f}x | >= {TARGET_SINGLE:g}x "
            f"({'met' if ratios['single_loop'] >= TARGET_SINGLE else 'NOT met'}) |",
            f"| {batch['name']} | {fmt_rate(batch['median'])} | {batch['unit']} "
            f"| {ratios['single_batch']:.2f}x | - |",
            f"| {fleet['name']} | {fmt_rate(fleet['median'])} | {fleet['unit']} "
            f"| {ratios['fleet']:.2f}x | >= {TARGET_FLEET:g}x "
            f"({'met' if ratios['fleet'] >= TARGET_FLEET else 'NOT met'}) |",
        ]
    return "\n".join(rows)


def inner_main(args: argparse.Namespace) -> None:
    # Fail early and clearly on a missing pfc, before spending time on JSBSim.
    pfc = None if args.no_pfc else import_pfc()

    machine = machine_info()
    print("## Machine")
    for key, value in machine.items():
        print(f"  {key}: {value}")
    print(
        f"\n## Config\n  dt: 1/{round(1 / DT)} s, steps per sample: {args.steps}, "
        f"warm-up steps: {args.warmup}, repeats: {args.repeats}"
    )
    if not args.no_pfc:
        print(
            f"  fleet: n={args.fleet_size}, calls per sample: {args.fleet_calls}, "
            f"warm-up calls: {args.fleet_warmup}"
        )

    print("\n## JSBSim", flush=True)
    jsb = bench_jsbsim(args)
    trim = jsb["trim"]
    print(f"  model: {JSB_MODEL} from {jsb['root_dir']}")
    print(
        f"  IC: {JSB_ALT_FT:g} ft, {JSB_VC_KTS:g} KCAS; trim "
        f"{'ok' if trim['ok'] else 'FAILED (' + str(trim['error']) + ')'}: "
        f"throttle {trim['throttle']:.3f}, pitch trim {trim['pitch_trim']:.3f}, "
        f"theta {trim['theta_deg']:.2f} deg"
    )
    print_state("flight", jsb["start"], jsb["end"])
    print(
        f"  engine rpm {jsb['end']['engine_rpm']:.0f} "
        f"({'running' if jsb['engine_running'] else 'NOT running'}), "
        f"level: {jsb['level']}"
    )
    print(f"  {fmt_rate(jsb['median'])} steps/s (median)")

    results: dict[str, Any] = {
        "machine": machine,
        "config": {
            "dt": DT,
            "steps": args.steps,
            "warmup": args.warmup,
            "repeats": args.repeats,
            "fleet_size": None if args.no_pfc else args.fleet_size,
            "fleet_calls": None if args.no_pfc else args.fleet_calls,
            "fleet_warmup": None if args.no_pfc else args.fleet_warmup,
        },
        "jsbsim": jsb,
    }

    if pfc is not None:
        print("\n## pfc single aircraft", flush=True)
        single = bench_pfc_single(pfc, args)
        loop, batch = single["loop"], single["batch"]
        print("  trim: " + ", ".join(f"{k} {v:.4g}" for k, v in loop["trim"].items()))
        print_state("loop ", loop["start"], loop["end"])
        print_state("batch", batch["start"], batch["end"])
        print(f"  loop : {fmt_rate(loop['median'])} steps/s (median)")
        print(f"  batch: {fmt_rate(batch['median'])} steps/s (median)")

        print("\n## pfc Fleet", flush=True)
        fleet = bench_pfc_fleet(pfc, args)
        if fleet["mean_altitude_start_m"] is not None:
            print(
                f"  mean altitude {fleet['mean_altitude_start_m']:.1f} m -> "
                f"{fleet['mean_altitude_end_m']:.1f} m, level: {fleet['level']}"
            )
        print(f"  {fmt_rate(fleet['median'])} aircraft-steps/s (median)")

        base = jsb["median"]
        results["pfc"] = {**single, "fleet": fleet}
        results["ratios"] = {
            "single_loop": loop["median"] / base,
            "single_batch": batch["median"] / base,
            "fleet": fleet["median"] / base,
        }
        results["targets"] = {"single_loop": TARGET_SINGLE, "fleet": TARGET_FLEET}

    print("\n## Summary (medians)\n")
    print(markdown_table(results))

    if args.json:
        path = Path(args.json)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(results, indent=2) + "\n")
        print(f"\nwrote {path}")


# --------------------------------------------------------------------------
# Entry point.
# --------------------------------------------------------------------------


def positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def non_negative_int(text: str) -> int:
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def parse_args(argv: list[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        description="Benchmark pfc against JSBSim (c172p) side by side; "
        "prints medians and ratios, optionally writes JSON.",
    )
    p.add_argument("--steps", type=positive_int, default=20000,
                   help="steps per timed sample, single aircraft (default 20000)")
    p.add_argument("--warmup", type=non_negative_int, default=2000,
                   help="untimed warm-up steps before each single-aircraft "
                   "measurement (default 2000)")
    p.add_argument("--repeats", type=positive_int, default=5,
                   help="timed samples per measurement; the median is reported "
                   "(default 5)")
    p.add_argument("--fleet-size", type=positive_int, default=1024,
                   help="aircraft in the pfc Fleet (default 1024)")
    p.add_argument("--fleet-calls", type=positive_int, default=200,
                   help="fleet.step() calls per timed sample (default 200)")
    p.add_argument("--fleet-warmup", type=non_negative_int, default=20,
                   help="untimed fleet.step() calls before measuring (default 20)")
    p.add_argument("--json", metavar="PATH",
                   help="also write all results and samples as JSON to PATH")
    p.add_argument("--no-pfc", action="store_true",
                   help="measure JSBSim only (do not install or import pfc)")
    p.add_argument("--skip-install", action="store_true",
                   help="reuse the existing venv as is: no venv creation, no pip")
    p.add_argument("--venv", default=str(DEFAULT_VENV),
                   help="virtual environment to create/use "
                   "(default <repo>/target/bench-venv)")
    p.add_argument("--pfc-source", default=str(REPO_ROOT),
                   help="what `pip install` gets for pfc: a source tree or a "
                   "built wheel (default: the repository root)")
    p.add_argument("--inner", action="store_true",
                   help="run the benchmark in the current interpreter, without "
                   "the venv bootstrap (used by the re-exec)")
    return p.parse_args(argv)


def main() -> None:
    argv = sys.argv[1:]
    args = parse_args(argv)
    if args.inner:
        inner_main(args)
    else:
        bootstrap(args, argv)


if __name__ == "__main__":
    main()
