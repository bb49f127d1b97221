"""pfc: a force-based fixed-wing flight model on rapier.

The native module ``pfc._pfc`` (Rust, pyo3) does the work; this package re-exports its public
names. The guide is ``docs/python.md``; every name is typed in ``pfc/_pfc.pyi``.

Frames: world +Y up (gravity along -Y), heading 0 along -Z and 90 along +X; body +X right,
+Y up, -Z forward (the nose). Quaternions are ``(x, y, z, w)``, scalar last. Units are SI
(m, s, kg, N, rad/s) except where a name says otherwise (``_deg``, ``_kmh``) and the signals,
whose units are in ``SIGNAL_UNITS``.

Names follow one convention:

- Arguments, properties, dict keys and TypedDict fields (``pfc.types``) are snake_case. Their
  values are SI (m, m/s, s, N, rad/s, kg) and carry no unit suffix: ``trim(airspeed=50.0)`` is
  m/s, ``trim()["thrust"]`` is N, ``Pilot(target_altitude=300.0)`` is m.
- A value in any other unit says so with a suffix: ``_deg`` (degrees), ``_kmh`` (km/h), and
  ``rpm`` (rev/min) for engine speed. Fractions and coefficients (``throttle``, ``hull``, ``cl``)
  are dimensionless and carry none.
- Signal names (the keys of ``Sim.signals``, ``Fleet.signals`` and ``SIGNAL_UNITS``) are the
  gauges' names as docs/model.md §8 lists them (``airspeed``, ``altitudeAGL``, ``gLoad``,
  ``EngineRPM_1``) in the gauges' units (``airspeed`` in km/h): look them up in ``SIGNAL_UNITS``.
- ``aircraft`` is an aircraft definition (preset name, TOML path or dict) where an aircraft is
  made (``Sim``, ``Fleet``, ``add_aircraft``) and an aircraft index (int, default 0) where one is
  read or driven (``get_signals(aircraft=1)``); a ``Fleet`` takes ``indices`` (a sequence).
  ``n`` is a count: of steps in ``step(n)``, of aircraft in ``Fleet(n=...)``; the number of
  aircraft of either kind is ``aircraft_count``.
- Constants are UPPER_CASE tuples or mappings (``PRESETS``, ``CONTROL_COLUMNS``,
  ``Pilot.DEFAULTS``); exceptions end in ``Error`` and derive from ``PfcError``.

Older names that broke the convention still work as aliases: the trim keys ``thrust_n``,
``drag_n`` and ``lift_n`` (now ``thrust``, ``drag``, ``lift``) and ``Fleet.n`` (also
``Fleet.aircraft_count``).

>>> import pfc
>>> sim = pfc.Sim("trainer")
>>> sim.trim(airspeed=50.0, altitude=1000.0)["throttle"] > 0
True
"""

from __future__ import annotations

# The exception tree is defined in pfc.errors (the native module raises those classes); the names
# are listed here and in __all__ because type checkers read them statically.
from .errors import (
    PfcError,
    DefinitionError,
    PresetError,
    AircraftFileError,
    ArgumentError,
    ShapeError,
    AircraftIndexError,
    WindError,
    SnapshotError,
    TrimError,
    BusyError,
    InternalError,
)
from ._pfc import (
    CONTROL_COLUMNS,
    OBSERVATION_COLUMNS,
    PRESETS,
    RUNWAY_LENGTH_M,
    RUNWAY_WIDTH_M,
    SIGNAL_UNITS,
    Fleet,
    Pilot,
    Sim,
    Snapshot,
    __version__,
    aircraft_definition,
    attitude,
    panel_corners,
    presets,
    surface_coefficients,
    wind_from,
)

__all__ = [
    "CONTROL_COLUMNS",
    "OBSERVATION_COLUMNS",
    "PRESETS",
    "RUNWAY_LENGTH_M",
    "RUNWAY_WIDTH_M",
    "SIGNAL_UNITS",
    "Fleet",
    "Pilot",
    "Sim",
    "Snapshot",
    "__version__",
    "aircraft_definition",
    "attitude",
    "panel_corners",
    "presets",
    "surface_coefficients",
    "wind_from",
    "PfcError",
    "DefinitionError",
    "PresetError",
    "AircraftFileError",
    "ArgumentError",
    "ShapeError",
    "AircraftIndexError",
    "WindError",
    "SnapshotError",
    "TrimError",
    "BusyError",
    "InternalError",
]
