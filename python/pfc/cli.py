"""The ``pfc`` command.

``pfc fly``   flies the scripted mission (takeoff, climb, turn, cruise; ``pfc.Pilot.DEFAULTS``)
              with pfc-rapier's pilot, prints the main signals once per simulated second, and writes a
              plot (matplotlib) and optionally a CSV of the flight.
``pfc polar`` plots Cl, Cd and L/D of one surface over -180..180 degrees for both lift models,
              over the measured NACA 0015 section data (Sheldahl & Klimas 1981, Re = 160 000).

The plots need the ``cli`` extra: ``pip install "pfc[cli]"`` (matplotlib and tqdm). Without it
both commands still print their tables.
"""

from __future__ import annotations

import argparse
import csv
import sys
from importlib import resources
from pathlib import Path
from typing import Any, Callable, Sequence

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


def _parse_wind(text: str | None) -> tuple[float, float, float] | None:
    if text is None:
        return None
    try:
        speed_s, from_s = text.split(",")
        return pfc.wind_from(float(speed_s), float(from_s))
    except ValueError:
        raise SystemExit(
            f"pfc fly: --wind expects SPEED,FROM_DEG (m/s and compass degrees the wind blows "
            f"from, e.g. 5,270), got {text!r}"
        ) from None


# -------------------------------------------------------------------------------------------
# pfc fly
# -------------------------------------------------------------------------------------------


def fly(
    aircraft: str = "trainer",
    seconds: float = 120.0,
    wind: tuple[float, float, float] | None = None,
    *,
    seed: int = 0,
    echo: Callable[[str], None] = print,
    progress: bool = True,
) -> dict[str, np.ndarray]:
    """Fly the scripted mission for ``seconds`` and return the samples (``FLY_COLUMNS``)."""
    sim = pfc.Sim(aircraft, seed=seed, wind=wind)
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


def _cmd_fly(args: argparse.Namespace) -> int:
    wind = _parse_wind(args.wind)
    flight = fly(
        args.aircraft, args.seconds, wind, seed=args.seed, progress=not args.no_progress
    )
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
    p = argparse.ArgumentParser(
        prog="pfc", description="pfc: a force-based fixed-wing flight model on rapier."
    )
    p.add_argument("--version", action="version", version=f"pfc {pfc.__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    f = sub.add_parser(
        "fly",
        help="fly the scripted takeoff, climb and turn; print signals, plot the flight",
        description=f"Fly the scripted mission (takeoff, climb to "
        f"{pfc.Pilot.DEFAULTS['target_altitude']:g} m, {pfc.Pilot.DEFAULTS['turn_deg']:g} deg "
        "turn, cruise) and print the main signals once per simulated second.",
    )
    f.add_argument("--aircraft", default=pfc.PRESETS[0], help="preset name or TOML file")
    f.add_argument("--seconds", type=float, default=120.0, help="simulated time (default 120)")
    f.add_argument(
        "--wind",
        metavar="SPEED,FROM_DEG",
        help="steady wind: speed in m/s and the compass direction it blows from, e.g. 5,270",
    )
    f.add_argument("--seed", type=int, default=0, help="gust seed")
    f.add_argument("--plot", default="flight.png", help="PNG to write (default flight.png)")
    f.add_argument("--no-plot", dest="plot", action="store_const", const=None)
    f.add_argument("--csv", help=f"CSV of the flight to write, columns {', '.join(FLY_COLUMNS)}")
    f.add_argument("--no-progress", action="store_true", help="no progress bar")
    f.set_defaults(run=_cmd_fly)

    q = sub.add_parser(
        "polar",
        help="plot Cl, Cd and L/D of a surface for both lift models against NACA 0015 data",
    )
    q.add_argument("--aircraft", default=pfc.PRESETS[0], help="preset name or TOML file")
    q.add_argument("--surface", help="surface name or index (default: the first)")
    q.add_argument("--deflection", type=float, default=0.0, help="control deflection, deg")
    q.add_argument("--plot", default="polar.png", help="PNG to write (default polar.png)")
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
        return 2


if __name__ == "__main__":
    sys.exit(main())
