"""pfc: a force-based fixed-wing flight model on rapier.

The native module ``pfc._pfc`` (Rust, pyo3) does the work; this package re-exports its public
names. The guide is ``docs/python.md``; every name is typed in ``pfc/_pfc.pyi``.

Frames: world +Y up (gravity along -Y), heading 0 along -Z and 90 along +X; body +X right,
+Y up, -Z forward (the nose). Quaternions are ``(x, y, z, w)``, scalar last. Units are SI
(m, s, kg, N, rad/s) except where a name says otherwise (``_deg``, ``_kmh``) and the signals,
whose units are in ``SIGNAL_UNITS``.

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
    InternalError,
)
from ._pfc import (
    CONTROL_COLUMNS,
    OBSERVATION_COLUMNS,
    PRESETS,
    SIGNAL_UNITS,
    Fleet,
    Pilot,
    Sim,
    Snapshot,
    __version__,
    aircraft_definition,
    attitude,
    presets,
    surface_coefficients,
    wind_from,
)

__all__ = [
    "CONTROL_COLUMNS",
    "OBSERVATION_COLUMNS",
    "PRESETS",
    "SIGNAL_UNITS",
    "Fleet",
    "Pilot",
    "Sim",
    "Snapshot",
    "__version__",
    "aircraft_definition",
    "attitude",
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
    "InternalError",
]
