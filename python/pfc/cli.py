"""The ``pfc`` command.

``pfc fly``   flies the scripted mission (takeoff, climb, turn, cruise; ``pfc.Pilot.DEFAULTS``)
              with pfc-rapier's pilot, prints the main signals once per simulated second, and writes a
              plot (matplotlib) and optionally a CSV of the flight. ``--rerun flight.rrd`` also
              writes a 3D replay (``pfc.replay``; ``--rerun`` alone spawns rerun's viewer), which
              needs the ``viz`` extra: without it the command says how to get it and exits 2.
``pfc polar`` plots Cl, Cd and L/D of one surface over -180..180 degrees for both lift models,
              over the measured NACA 0015 section data (Sheldahl & Klimas 1981, Re = 160 000).

The plots need the ``cli`` extra: ``pip install "pfc[cli]"`` (matplotlib and tqdm). Without it
both commands still print their tables.

Every argument is checked while the command line is parsed, before anything flies: a number that
is not finite or out of its range, an aircraft that does not load, an output file (``--plot``,
``--csv``) whose directory does not exist or cannot be written, or a plot format matplotlib cannot
write. Each gets a one-line message naming the option and exit code 2, as do errors pfc raises
(``pfc.PfcError``); Ctrl-C stops a command with a one-line message and exit code 130.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys
from importlib import resources
from pathlib import Path
from typing import Any, Callable, NoReturn, Sequence

import numpy as np

import pfc

#: How to get the plotting and progress-bar dependencies.
CLI_EXTRA_HINT = 'pip install "pfc[cli]"'

#: Columns of ``pfc fly --csv``, in order: time, the position (m, world frame), the mission phase,
#: then these signals.
FLY_SIGNALS = (
    "altitude",
    "altitudeAGL",
    "airspeed",
    "groundspeed",
    "climbRate",
    "pitch",
    "bank",
    "heading",
    "angleOfAttack",
    "sideslip",
    "gLoad",
    "RPM",
    "EngineRPM_1",
    "throttle",
    "ElevatorAngle",
    "AileronAngle",
    "RudderAngle",
    "FlapAngle",
)
FLY_COLUMNS = ("time", "x", "y", "z", "phase") + FLY_SIGNALS

#: Samples per simulated second kept for the plot and the CSV.
SAMPLE_HZ = 10
#: Runs at least this long (simulated seconds) show a progress bar when tqdm is installed.
PROGRESS_MIN_SECONDS = 300.0
#: Longest ``pfc fly --seconds``: one simulated day. The pilot flies each step from Python (about
#: 10 µs), so a day takes minutes and keeps 864 000 samples; a longer run is a typo.
MAX_FLY_SECONDS = 86_400.0
#: Largest magnitude of a float argument: pfc computes in float32 (``pfc.ArgumentError`` refuses
#: more, ``out of range``).
FLOAT32_MAX = float(np.finfo(np.float32).max)
#: Exit code of a bad argument (argparse's) and of an error pfc raised.
EXIT_USAGE = 2
#: ``pfc fly --rerun`` with no file: stream to a viewer it spawns.
RERUN_SPAWN = ""
#: Default of ``pfc fly --rerun-every``: 30 records per simulated second at 1/120 s steps.
RERUN_EVERY = 4
#: Exit code after Ctrl-C (128 + SIGINT, the shell's convention).
EXIT_INTERRUPTED = 130


def _matplotlib() -> Any | None:
    """pyplot with the file-only Agg backend, or None when matplotlib is missing."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    return plt


def _progress(total: float, enabled: bool) -> Any | None:
    if not enabled:
        return None
    try:
        from tqdm import tqdm  # type: ignore[import-untyped,unused-ignore]
    except ImportError:
        return None
    return tqdm(total=total, unit="sim s", desc="pfc fly", file=sys.stderr, leave=False)


# -------------------------------------------------------------------------------------------
# Argument checks (argparse ``type=`` functions: each returns the value or raises
# ArgumentTypeError, which argparse reports as ``argument --name: <message>``)
# -------------------------------------------------------------------------------------------


def _finite(text: str) -> float:
    """A finite float that fits in float32."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    if abs(value) > FLOAT32_MAX:
        raise argparse.ArgumentTypeError(
            f"out of range: {text} does not fit in float32 (|x| <= {FLOAT32_MAX:.7g})"
        )
    return value


def _seconds(text: str) -> float:
    """Simulated seconds of ``pfc fly``: in (0, MAX_FLY_SECONDS]."""
    value = _finite(text)
    if not 0.0 < value <= MAX_FLY_SECONDS:
        raise argparse.ArgumentTypeError(
            f"must be a number of seconds in (0, {MAX_FLY_SECONDS:g}] (MAX_FLY_SECONDS, one "
            f"simulated day), got {text}"
        )
    return value


def _integer(text: str) -> int:
    """An integer, as Python's ``int`` reads it."""
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None


def _seed(text: str) -> int:
    """A gust seed: an integer in [0, 2**64), as ``pfc.Sim(seed=)`` takes."""
    value = _integer(text)
    if not 0 <= value < 2**64:
        raise argparse.ArgumentTypeError(f"must be an integer in [0, 2**64), got {text}")
    return value


def _wind(text: str) -> tuple[float, float, float]:
    """``SPEED,FROM_DEG`` (m/s >= 0, compass degrees) as the wind vector of ``pfc.wind_from``."""
    parts = text.split(",")
    if len(parts) != 2:
        raise argparse.ArgumentTypeError(
            f"expects SPEED,FROM_DEG (m/s and compass degrees the wind blows from, e.g. 5,270), "
            f"got {text!r}"
        )
    speed, from_deg = (_finite(p) for p in parts)
    if speed < 0.0:
        raise argparse.ArgumentTypeError(f"the speed must be >= 0 m/s, got {parts[0]}")
    return pfc.wind_from(speed, from_deg)


def _wind_text(text: str) -> str:
    """A ``--wind`` argument, checked with ``_wind`` and kept as typed (for the plot's title)."""
    _wind(text)
    return text


def _aircraft(text: str) -> str:
    """A preset name or a TOML file that loads (``pfc.aircraft_definition``)."""
    try:
        pfc.aircraft_definition(text)
    except pfc.PfcError as e:
        # The option already names the argument: "argument --aircraft: unknown preset ...".
        raise argparse.ArgumentTypeError(str(e).removeprefix("aircraft: ")) from None
    return text


def _output(text: str) -> str:
    """A file the command can write: not a directory, in a directory that exists and that (or the
    file itself, when it exists) is writable. Checked up front, not after the whole flight."""
    path = Path(text)
    if text == "":
        raise argparse.ArgumentTypeError("expected a file name, got ''")
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"cannot write {text!r}: it is a directory")
    folder = path.parent
    if not folder.is_dir():
        raise argparse.ArgumentTypeError(
            f"cannot write {text!r}: the directory {str(folder)!r} does not exist"
        )
    target, mode = (path, os.W_OK) if path.exists() else (folder, os.W_OK | os.X_OK)
    if not os.access(target, mode):
        raise argparse.ArgumentTypeError(f"cannot write {text!r}: permission denied")
    return text


def _plot(text: str) -> str:
    """A ``--plot`` file: writable (``_output``), in a format matplotlib writes (any name when
    matplotlib is missing: no plot is written then)."""
    _output(text)
    try:
        from matplotlib.backend_bases import FigureCanvasBase
    except ImportError:
        return text
    formats = FigureCanvasBase.get_supported_filetypes()
    suffix = Path(text).suffix.lstrip(".").lower()
    if suffix not in formats:
        raise argparse.ArgumentTypeError(
            f"cannot plot to {text!r}: the file name must end in one of "
            f"{', '.join('.' + f for f in sorted(formats))}"
        )
    return text


def _rrd(text: str) -> str:
    """A ``--rerun`` file: writable (``_output``) and named ``.rrd``, as rerun's viewer opens."""
    _output(text)
    if Path(text).suffix.lower() != ".rrd":
        raise argparse.ArgumentTypeError(
            f"cannot record to {text!r}: the file name must end in .rrd"
        )
    return text


def _every(text: str) -> int:
    """A positive step count (``--rerun-every``)."""
    value = _integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}")
    return value


class _Parser(argparse.ArgumentParser):
    """argparse with its errors on one line, ``pfc fly: argument --seconds: ...``, exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: {message} (see {self.prog} --help)\n")


# -------------------------------------------------------------------------------------------
# pfc fly
# -------------------------------------------------------------------------------------------


def fly(
    aircraft: str = "trainer",
    seconds: float = 180.0,
    wind: tuple[float, float, float] | None = None,
    *,
    seed: int = 0,
    echo: Callable[[str], None] = print,
    progress: bool = True,
    recorder: Callable[[pfc.Sim], Any] | None = None,
) -> dict[str, np.ndarray]:
    """Fly the scripted mission for ``seconds`` and return the samples (``FLY_COLUMNS``).

    ``recorder``: called with the ``Sim`` before the flight, it returns an object whose
    ``record()`` runs after every step and ``close()`` after the last (a ``pfc.replay.Recorder``).
    """
    sim = pfc.Sim(aircraft, seed=seed, wind=wind)
    rec = recorder(sim) if recorder is not None else None
    pilot = pfc.Pilot()
    steps_per_second = max(1, round(1.0 / sim.dt))
    sample_every = max(1, steps_per_second // SAMPLE_HZ)
    total_steps = round(seconds / sim.dt)
    rows: list[list[Any]] = []
    header = (
        f"{'t s':>5} {'phase':>8} {'alt m':>8} {'AGL m':>7} {'IAS km/h':>9} {'climb':>6} "
        f"{'pitch':>6} {'bank':>6} {'heading':>7} {'RPM':>6} {'thr':>5}"
    )
    bar = _progress(seconds, progress and seconds >= PROGRESS_MIN_SECONDS)
    out = bar.write if bar is not None else echo
    out(header)
    max_rpm = float(sim.definition()["engine"]["max_rpm"])
    for k in range(1, total_steps + 1):
        pilot.fly(sim)
        sim.step()
        if rec is not None:
            rec.record()
        if k % sample_every == 0 or k == total_steps:
            s = sim.signals
            p = sim.state["position"]
            rows.append(
                [sim.time, float(p[0]), float(p[1]), float(p[2]), pilot.phase]
                + [float(s.get(name, 0.0)) for name in FLY_SIGNALS]
            )
        if k % steps_per_second == 0:
            s = sim.signals
            out(
                f"{sim.time:>5.0f} {pilot.phase:>8} {s['altitude']:>8.1f} "
                f"{s['altitudeAGL']:>7.1f} {s['airspeed']:>9.1f} {s['climbRate']:>6.2f} "
                f"{s['pitch']:>6.1f} {s['bank']:>6.1f} {round(s['heading'], 1) % 360.0:>7.1f} "
                f"{s['RPM'] * max_rpm:>6.0f} {s['throttle']:>5.2f}"
            )
            if bar is not None:
                bar.update(1.0)
    if bar is not None:
        bar.close()
    if rec is not None:
        rec.close()
    columns: dict[str, np.ndarray] = {}
    for j, name in enumerate(FLY_COLUMNS):
        values = [r[j] for r in rows]
        columns[name] = np.array(values, dtype=object if name == "phase" else np.float64)
    return columns


def write_flight_csv(path: Path, flight: dict[str, np.ndarray]) -> None:
    """Write the samples of :func:`fly` as CSV with a header row of ``FLY_COLUMNS``."""
    n = len(flight["time"])
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(FLY_COLUMNS)
        for i in range(n):
            w.writerow(
                [flight[c][i] if c == "phase" else f"{flight[c][i]:.6g}" for c in FLY_COLUMNS]
            )


def plot_flight(path: Path, flight: dict[str, np.ndarray], title: str) -> bool:
    """One page: altitude, airspeed, attitude, ground track, RPM and controls. False without
    matplotlib."""
    plt = _matplotlib()
    if plt is None:
        return False
    t = flight["time"]
    fig, ax = plt.subplots(3, 2, figsize=(11, 11), constrained_layout=True)
    fig.suptitle(title)
    a = ax[0, 0]
    a.plot(t, flight["altitude"], label="altitude")
    a.plot(t, flight["altitudeAGL"], "--", label="altitudeAGL")
    a.set(xlabel="time (s)", ylabel="m", title="Altitude")
    a.legend()
    a = ax[0, 1]
    a.plot(t, flight["airspeed"], label="airspeed")
    a.plot(t, flight["groundspeed"], "--", label="groundspeed")
    a.set(xlabel="time (s)", ylabel="km/h", title="Speed")
    a.legend()
    a = ax[1, 0]
    for name in ("pitch", "bank", "angleOfAttack"):
        a.plot(t, flight[name], label=name)
    a.set(xlabel="time (s)", ylabel="deg", title="Attitude")
    a.legend()
    a = ax[1, 1]
    # East is +X, north is -Z.
    a.plot(flight["x"], -flight["z"])
    a.plot(flight["x"][:1], -flight["z"][:1], "go", label="start")
    a.plot(flight["x"][-1:], -flight["z"][-1:], "rs", label="end")
    a.set(xlabel="east, x (m)", ylabel="north, -z (m)", title="Ground track")
    a.set_aspect("equal", adjustable="datalim")
    a.legend()
    a = ax[2, 0]
    a.plot(t, flight["RPM"], label="RPM / max")
    a.plot(t, flight["throttle"], "--", label="throttle")
    a.set(xlabel="time (s)", ylabel="fraction", title="Engine", ylim=(-0.05, 1.05))
    a.legend()
    a = ax[2, 1]
    for name in ("ElevatorAngle", "AileronAngle", "RudderAngle"):
        a.plot(t, flight[name], label=name)
    a.set(xlabel="time (s)", ylabel="deg", title="Control surfaces")
    a.legend()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return True


def _rerun_recorder(target: str, every: int) -> Callable[[pfc.Sim], Any] | None:
    """A ``fly`` recorder writing ``target`` (a file, or a spawned viewer for ``RERUN_SPAWN``),
    or None when rerun is not installed."""
    try:
        from pfc.replay import Recorder, require_rerun

        require_rerun()
    except ImportError:
        return None

    def make(sim: pfc.Sim) -> Any:
        if target == RERUN_SPAWN:
            return Recorder(sim, spawn=True, every=every)
        return Recorder(sim, target, every=every)

    return make


def _cmd_fly(args: argparse.Namespace) -> int:
    wind = _wind(args.wind) if args.wind else None
    recorder = None
    if args.rerun is not None:
        recorder = _rerun_recorder(args.rerun, args.rerun_every)
        if recorder is None:
            from pfc.replay import VIZ_EXTRA_HINT

            print(
                f"pfc fly: --rerun needs rerun (the rerun-sdk package), which is not installed; "
                f"for it: {VIZ_EXTRA_HINT}",
                file=sys.stderr,
            )
            return EXIT_USAGE
    flight = fly(
        args.aircraft,
        args.seconds,
        wind,
        seed=args.seed,
        progress=not args.no_progress,
        recorder=recorder,
    )
    if args.rerun:
        print(f"wrote {args.rerun} (every {args.rerun_every} steps)")
    if args.csv:
        write_flight_csv(Path(args.csv), flight)
        print(f"wrote {args.csv} ({len(flight['time'])} rows)")
    if args.plot:
        title = f"pfc fly: {args.aircraft}, {args.seconds:g} s" + (
            f", wind {args.wind} (m/s, from deg)" if args.wind else ""
        )
        if plot_flight(Path(args.plot), flight, title):
            print(f"wrote {args.plot}")
        else:
            print(f"matplotlib is not installed, so no plot was written; for it: {CLI_EXTRA_HINT}")
    return 0


# -------------------------------------------------------------------------------------------
# pfc polar
# -------------------------------------------------------------------------------------------


def naca0015() -> dict[str, np.ndarray]:
    """The measured NACA 0015 section data shipped with pfc (alpha_deg 0..180, cl, cd)."""
    text = resources.files("pfc").joinpath("data/naca0015_re160k.csv").read_text()
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    rows = list(csv.reader(lines))
    header, body = rows[0], rows[1:]
    data = np.array([[float(x) for x in r] for r in body])
    return {name: data[:, j] for j, name in enumerate(header)}


def naca0015_symmetric() -> dict[str, np.ndarray]:
    """The NACA 0015 data over -180..180: a symmetric section has Cl(-a) = -Cl(a), Cd(-a) = Cd(a)."""
    d = naca0015()
    a, cl, cd = d["alpha_deg"], d["cl"], d["cd"]
    neg = a > 0
    return {
        "alpha_deg": np.concatenate([-a[neg][::-1], a]),
        "cl": np.concatenate([-cl[neg][::-1], cl]),
        "cd": np.concatenate([cd[neg][::-1], cd]),
    }


def polar(
    aircraft: str, surface: str | int | None, deflection_deg: float = 0.0
) -> dict[str, Any]:
    """Cl, Cd and L/D of a surface over -180..180 deg (0.5 deg steps) for both lift models."""
    definition = pfc.aircraft_definition(aircraft)
    names = [s["name"] for s in definition["surfaces"]]
    if not names:
        raise SystemExit(f"pfc polar: the aircraft {aircraft!r} has no surfaces")
    chosen: str | int = names[0] if surface is None else surface
    alpha = np.arange(-180.0, 180.0 + 0.25, 0.5)
    out: dict[str, Any] = {"alpha_deg": alpha, "surface": chosen}
    for model in ("spec", "khan_nahon"):
        cl, cd, _cm = pfc.surface_coefficients(
            aircraft, chosen, alpha, model=model, deflection_deg=deflection_deg
        )
        out[model] = {"cl": cl, "cd": cd, "ld": cl / np.maximum(cd, 1e-9)}
    return out


def plot_polar(path: Path, p: dict[str, Any], title: str) -> bool:
    """Cl, Cd and L/D against alpha, both models and the NACA 0015 data. False without
    matplotlib."""
    plt = _matplotlib()
    if plt is None:
        return False
    ref = naca0015_symmetric()
    a = p["alpha_deg"]
    fig, ax = plt.subplots(3, 1, figsize=(9, 11), sharex=True, constrained_layout=True)
    fig.suptitle(title)
    labels = {"spec": "spec model (PFC)", "khan_nahon": "Khan & Nahon 2015"}
    for key, ylabel in (("cl", "Cl"), ("cd", "Cd"), ("ld", "L/D")):
        axis = ax[{"cl": 0, "cd": 1, "ld": 2}[key]]
        for model in ("spec", "khan_nahon"):
            axis.plot(a, p[model][key], label=labels[model])
        if key == "ld":
            ref_y = ref["cl"] / np.maximum(ref["cd"], 1e-9)
        else:
            ref_y = ref[key]
        axis.plot(ref["alpha_deg"], ref_y, "k.", ms=3, label="NACA 0015, Re 160k (measured)")
        axis.set(ylabel=ylabel)
        axis.grid(True, alpha=0.3)
        axis.legend(loc="best", fontsize="small")
    ax[2].set(xlabel="angle of attack (deg)", xlim=(-180, 180))
    ax[2].set_ylim(-30, 30)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return True


def _cmd_polar(args: argparse.Namespace) -> int:
    surface: str | int | None = args.surface
    if isinstance(surface, str) and surface.lstrip("-").isdigit():
        surface = int(surface)
    p = polar(args.aircraft, surface, args.deflection)
    ref = naca0015()
    print(f"{args.aircraft}, surface {p['surface']!r}, deflection {args.deflection:g} deg")
    print(
        f"{'alpha':>6} {'Cl spec':>8} {'Cd spec':>8} {'Cl K&N':>8} {'Cd K&N':>8} "
        f"{'Cl NACA':>8} {'Cd NACA':>8}"
    )
    for alpha in (0, 5, 10, 15, 20, 30, 45, 60, 90, 120, 150, 180):
        i = int(np.argmin(np.abs(p["alpha_deg"] - alpha)))
        j = int(np.argmin(np.abs(ref["alpha_deg"] - alpha)))
        s, k = p["spec"], p["khan_nahon"]
        print(
            f"{alpha:>6} {s['cl'][i]:>8.3f} {s['cd'][i]:>8.3f} {k['cl'][i]:>8.3f} "
            f"{k['cd'][i]:>8.3f} {ref['cl'][j]:>8.3f} {ref['cd'][j]:>8.3f}"
        )
    if args.plot:
        title = f"pfc polar: {args.aircraft}, surface {p['surface']!r}"
        if plot_polar(Path(args.plot), p, title):
            print(f"wrote {args.plot}")
        else:
            print(f"matplotlib is not installed, so no plot was written; for it: {CLI_EXTRA_HINT}")
    return 0


# -------------------------------------------------------------------------------------------
# Entry point
# -------------------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="pfc", description="pfc: a force-based fixed-wing flight model on rapier.")
    p.add_argument("--version", action="version", version=f"pfc {pfc.__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    f = sub.add_parser(
        "fly",
        help="fly the scripted takeoff, climb and turn; print signals, plot the flight",
        description=f"Fly the scripted mission (takeoff, climb to "
        f"{pfc.Pilot.DEFAULTS['target_altitude']:g} m, {pfc.Pilot.DEFAULTS['turn_deg']:g} deg "
        "turn, cruise) and print the main signals once per simulated second.",
    )
    f.add_argument(
        "--aircraft", type=_aircraft, default=pfc.PRESETS[0], help="preset name or TOML file"
    )
    f.add_argument(
        "--seconds",
        type=_seconds,
        default=180.0,
        help=f"simulated time, s (default 180, at most {MAX_FLY_SECONDS:g})",
    )
    f.add_argument(
        "--wind",
        type=_wind_text,
        metavar="SPEED,FROM_DEG",
        help="steady wind: speed in m/s and the compass direction it blows from, e.g. 5,270",
    )
    f.add_argument("--seed", type=_seed, default=0, help="gust seed, 0 .. 2**64-1")
    f.add_argument(
        "--plot", type=_plot, default="flight.png", help="PNG to write (default flight.png)"
    )
    f.add_argument("--no-plot", dest="plot", action="store_const", const=None)
    f.add_argument(
        "--csv",
        type=_output,
        help=f"CSV of the flight to write, columns {', '.join(FLY_COLUMNS)}",
    )
    f.add_argument(
        "--rerun",
        type=_rrd,
        nargs="?",
        const=RERUN_SPAWN,
        metavar="FILE.rrd",
        help="record a 3D replay to FILE.rrd for rerun's viewer; alone, spawn the viewer "
        "(needs the viz extra: pip install 'pfc[viz]')",
    )
    f.add_argument(
        "--rerun-every",
        type=_every,
        default=RERUN_EVERY,
        metavar="K",
        help=f"record every K-th step (default {RERUN_EVERY}: 30 per simulated second)",
    )
    f.add_argument("--no-progress", action="store_true", help="no progress bar")
    f.set_defaults(run=_cmd_fly)

    q = sub.add_parser(
        "polar",
        help="plot Cl, Cd and L/D of a surface for both lift models against NACA 0015 data",
    )
    q.add_argument(
        "--aircraft", type=_aircraft, default=pfc.PRESETS[0], help="preset name or TOML file"
    )
    q.add_argument("--surface", help="surface name or index (default: the first)")
    q.add_argument(
        "--deflection", type=_finite, default=0.0, help="control deflection, deg (clamped to ±45)"
    )
    q.add_argument(
        "--plot", type=_plot, default="polar.png", help="PNG to write (default polar.png)"
    )
    q.add_argument("--no-plot", dest="plot", action="store_const", const=None)
    q.set_defaults(run=_cmd_polar)

    sub.add_parser("presets", help="list the built-in aircraft").set_defaults(
        run=lambda _a: print("\n".join(pfc.presets())) or 0
    )
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args))
    except pfc.PfcError as e:
        print(f"pfc {args.command}: {e}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"pfc {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except OSError as e:
        print(f"pfc {args.command}: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
