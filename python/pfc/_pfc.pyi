"""Type stubs of the native module ``pfc._pfc`` (checked by ``python -m mypy.stubtest pfc``).

Frames: world +Y up (gravity -Y), heading 0 along -Z, 90 along +X; body +X right, +Y up,
-Z forward. Quaternions are ``(x, y, z, w)``, scalar last, body to world. SI units unless a
name says otherwise; signal units are in ``SIGNAL_UNITS``.
"""

import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, ClassVar, Final, Literal, Protocol, Union, final, overload

import numpy as np
import numpy.typing as npt

from pfc.types import Contacts, Controls, FleetContacts, Health, State, Surface, Trim

__all__ = [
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
    "Sim",
    "Fleet",
    "Snapshot",
    "Pilot",
    "aircraft_definition",
    "presets",
    "surface_coefficients",
    "wind_from",
    "attitude",
    "OBSERVATION_COLUMNS",
    "CONTROL_COLUMNS",
    "SIGNAL_UNITS",
    "PRESETS",
    "RUNWAY_LENGTH_M",
    "RUNWAY_WIDTH_M",
    "__version__",
]

__version__: Final[str]

#: Signal name -> unit ("km/h", "m", "m/s", "g", "deg", "1" = dimensionless fraction). The
#: per-engine signals appear as the templates "EngineRPM_n" and "PropellerAngle_n".
SIGNAL_UNITS: Final[dict[str, str]]
#: Columns of ``Fleet.observations``: x y z (m), vx vy vz (m/s), qx qy qz qw, wx wy wz (rad/s).
OBSERVATION_COLUMNS: Final[tuple[str, ...]]
#: Columns of ``Fleet.controls``: pitch, roll, yaw, throttle, flaps, brake_left, brake_right.
CONTROL_COLUMNS: Final[tuple[str, ...]]
#: The names of the built-in aircraft (pfc-rapier's presets), the default ("trainer") first.
PRESETS: Final[tuple[str, ...]]
#: The default scene's runway, m: from its threshold at the origin along -Z, centred on x = 0.
RUNWAY_LENGTH_M: Final[float]
RUNWAY_WIDTH_M: Final[float]

_Vector = Union[Sequence[float], npt.ArrayLike]
#: One float per selected aircraft (``Fleet.trim``'s ``airspeed`` and ``altitude``).
_PerAircraft = Union[Sequence[float], npt.NDArray[Any]]

class _WindObject(Protocol):
    def wind(self, position: npt.NDArray[np.float64], time: float, /) -> _Vector: ...

#: A preset name, a path to a TOML file, or a dict of the same schema.
_AircraftLike = Union[str, os.PathLike[str], Mapping[str, Any]]
#: None (calm), a constant vector (m/s, world frame), a callable (position, time) -> vector,
#: or an object with a wind(position, time) method.
_WindLike = Union[
    None,
    _Vector,
    Callable[[npt.NDArray[np.float64], float], _Vector],
    _WindObject,
]

# ---------------------------------------------------------------------------------------------
# Errors
# ---------------------------------------------------------------------------------------------

# The classes are defined in pfc.errors; the native module re-exports them.
from pfc.errors import (
    PfcError as PfcError,
    DefinitionError as DefinitionError,
    PresetError as PresetError,
    AircraftFileError as AircraftFileError,
    ArgumentError as ArgumentError,
    ShapeError as ShapeError,
    AircraftIndexError as AircraftIndexError,
    WindError as WindError,
    SnapshotError as SnapshotError,
    TrimError as TrimError,
    BusyError as BusyError,
    InternalError as InternalError,
)

# ---------------------------------------------------------------------------------------------
# Functions
# ---------------------------------------------------------------------------------------------

def presets() -> list[str]:
    """The names of the built-in aircraft, the default ("trainer") first: ``list(PRESETS)``."""

def aircraft_definition(aircraft: _AircraftLike) -> dict[str, Any]:
    """The full, validated definition (every default filled in) as a dict of the TOML schema."""

def surface_coefficients(
    aircraft: _AircraftLike,
    surface: str | int,
    alpha_deg: npt.ArrayLike,
    *,
    model: str | None = None,
    deflection_deg: float = 0.0,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """(cl, cd, cm) of one surface at each angle of attack (1-D float64 arrays).

    ``model`` is None (the surface's own), "spec" or "khan_nahon".
    """

def wind_from(speed: float, from_deg: float) -> tuple[float, float, float]:
    """The wind vector (m/s, world) of ``speed`` m/s blowing from compass ``from_deg``."""

def attitude(
    heading_deg: float = 0.0, pitch_deg: float = 0.0, bank_deg: float = 0.0
) -> tuple[float, float, float, float]:
    """The quaternion (x, y, z, w) of a heading, pitch and bank (deg)."""

# ---------------------------------------------------------------------------------------------
# Classes
# ---------------------------------------------------------------------------------------------

@final
class Snapshot:
    """The exact state of a Sim or a Fleet; restore it with ``restore``.

    ``to_bytes`` / ``from_bytes`` (and pickle, through them) carry it to a file or another
    process; a snapshot read back restores into any Sim or Fleet of the same aircraft, n, dt
    (and, for a Fleet, ccd, wind, first_index, fleet_size).
    """

    @property
    def time(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def kind(self) -> Literal["Sim", "Fleet"]: ...
    @property
    def aircraft_count(self) -> int: ...
    def to_bytes(self) -> bytes: ...
    @classmethod
    def from_bytes(cls, data: bytes | bytearray) -> Snapshot: ...
    def __reduce__(self) -> tuple[Callable[[bytes], Snapshot], tuple[bytes]]: ...

class _Simulation(Protocol):
    """What ``Sim`` and ``Fleet`` share (a typing device: there is no such class at run time)."""

    @property
    def aircraft_count(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def seed(self) -> int: ...
    @property
    def ccd(self) -> bool: ...
    @property
    def time(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def signal_units(self) -> dict[str, str]: ...
    def snapshot(self) -> Snapshot: ...
    def restore(self, snapshot: Snapshot) -> None: ...

@final
class Sim(_Simulation):
    """One world with a ground and runway, one aircraft or more, and a wind.

    One call at a time: a call made while another runs (from the wind callback, or from another
    thread while ``step`` has released the interpreter) raises ``BusyError``. A long ``step`` or
    ``run`` stops on Ctrl-C at a step boundary (``KeyboardInterrupt``).
    """

    def __new__(
        cls,
        aircraft: _AircraftLike = "trainer",
        *,
        seed: int = 0,
        dt: float = ...,
        wind: _WindLike = None,
        ccd: bool = True,
    ) -> Sim: ...
    def add_aircraft(
        self,
        aircraft: _AircraftLike = "trainer",
        *,
        position: _Vector | None = None,
        velocity: _Vector | None = None,
        attitude: _Vector | None = None,
        angular_velocity: _Vector | None = None,
    ) -> int: ...
    def set_controls(
        self,
        *,
        pitch: float | None = None,
        roll: float | None = None,
        yaw: float | None = None,
        throttle: float | None = None,
        flaps: float | None = None,
        brake_left: float | None = None,
        brake_right: float | None = None,
        brakes: float | None = None,
        aircraft: int = 0,
    ) -> None: ...
    def get_controls(self, aircraft: int = 0) -> Controls: ...
    @property
    def controls(self) -> Controls: ...
    def set_health(
        self,
        *,
        hull: float | None = None,
        destroyed: bool | None = None,
        failed_engines: Iterable[int] | None = None,
        aircraft: int = 0,
    ) -> None: ...
    def get_health(self, aircraft: int = 0) -> Health: ...
    def step(self, n: int = 1) -> None: ...
    def run(self, seconds: float) -> None: ...
    def get_signals(self, aircraft: int = 0) -> dict[str, float]: ...
    @property
    def signals(self) -> dict[str, float]: ...
    def get_state(self, aircraft: int = 0) -> State: ...
    @property
    def state(self) -> State: ...
    def set_state(
        self,
        *,
        position: _Vector | None = None,
        velocity: _Vector | None = None,
        attitude: _Vector | None = None,
        angular_velocity: _Vector | None = None,
        aircraft: int = 0,
    ) -> None: ...
    def get_contacts(self, aircraft: int = 0) -> Contacts: ...
    @property
    def contacts(self) -> Contacts: ...
    def get_surfaces(self, aircraft: int = 0) -> list[Surface]: ...
    @property
    def surfaces(self) -> list[Surface]: ...
    def debug_lines(
        self, aircraft: int | None = None
    ) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]: ...
    def trim(
        self,
        airspeed: float = 50.0,
        altitude: float = 1000.0,
        *,
        flaps: float = 0.0,
        flight_path_deg: float = 0.0,
        aircraft: int = 0,
    ) -> Trim: ...
    def set_wind(self, wind: _Vector, *, aircraft: int = 0) -> None: ...
    def reset(self, *, seed: int | None = None) -> None: ...
    def definition(self, aircraft: int = 0) -> dict[str, Any]: ...

@final
class Fleet(_Simulation):
    """N aircraft of one type, stepped together on every core.

    One call at a time: a call from another thread while ``step`` runs raises ``BusyError``. A
    long ``step`` stops on Ctrl-C with every aircraft at the same step and the arrays filled for
    it. A call that must write ``controls``, ``observations`` or ``signal_array`` after it was
    made read-only (or reinterpreted in place) raises ``ArgumentError`` naming it.
    """

    def __new__(
        cls,
        aircraft: _AircraftLike = "trainer",
        n: int = 1024,
        *,
        dt: float = ...,
        seed: int = 0,
        threads: int | None = None,
        wind: _Vector | None = None,
        ccd: bool = True,
        first_index: int = 0,
        fleet_size: int | None = None,
    ) -> Fleet: ...
    def step(self, controls: npt.NDArray[np.float32] | None = None, n: int = 1) -> None: ...
    @overload
    def trim(
        self,
        airspeed: float = 50.0,
        altitude: float = 1000.0,
        *,
        flaps: float = 0.0,
        flight_path_deg: float = 0.0,
        indices: npt.ArrayLike | None = None,
    ) -> Trim: ...
    @overload
    def trim(
        self,
        airspeed: float | _PerAircraft = 50.0,
        altitude: float | _PerAircraft = 1000.0,
        *,
        flaps: float = 0.0,
        flight_path_deg: float | _PerAircraft = 0.0,
        indices: npt.ArrayLike | None = None,
    ) -> Trim | list[Trim]: ...
    def set_wind(self, wind: npt.ArrayLike, *, indices: npt.ArrayLike | None = None) -> None: ...
    @property
    def aircraft_wind(self) -> npt.NDArray[np.float32]: ...
    def reset(self, indices: npt.ArrayLike | None = None, *, seed: int | None = None) -> None: ...
    def set_state(
        self,
        *,
        position: npt.ArrayLike | None = None,
        velocity: npt.ArrayLike | None = None,
        attitude: npt.ArrayLike | None = None,
        angular_velocity: npt.ArrayLike | None = None,
        indices: npt.ArrayLike | None = None,
    ) -> None: ...
    @property
    def controls(self) -> npt.NDArray[np.float32]: ...
    @property
    def observations(self) -> npt.NDArray[np.float32]: ...
    @property
    def signal_array(self) -> npt.NDArray[np.float32]: ...
    @property
    def signals(self) -> dict[str, npt.NDArray[np.float32]]: ...
    @property
    def signal_columns(self) -> tuple[str, ...]: ...
    @property
    def contacts(self) -> FleetContacts: ...
    @property
    def spawn_positions(self) -> npt.NDArray[np.float32]: ...
    @property
    def n(self) -> int: ...
    def __len__(self) -> int: ...
    @property
    def threads(self) -> int: ...
    @property
    def first_index(self) -> int: ...
    @property
    def fleet_size(self) -> int | None: ...
    @property
    def world_sizes(self) -> tuple[int, ...]: ...
    def definition(self) -> dict[str, Any]: ...

@final
class Pilot:
    """pfc-rapier's scripted mission: takeoff, climb, turn, cruise.

    An omitted argument takes its value from ``Pilot.DEFAULTS`` (pfc-rapier's mission defaults).
    """

    #: Argument name -> default value (m, deg, km/h), read-only.
    DEFAULTS: ClassVar[Mapping[str, float]]
    def __new__(
        cls,
        *,
        target_altitude: float | None = None,
        turn_deg: float | None = None,
        turn_bank_deg: float | None = None,
        climb_pitch_deg: float | None = None,
        rotate_speed_kmh: float | None = None,
        cruise_speed_kmh: float | None = None,
    ) -> Pilot: ...
    def fly(self, sim: Sim, aircraft: int = 0) -> Controls: ...
    @property
    def config(self) -> dict[str, float]: ...
    @property
    def phase(self) -> str: ...
    @property
    def turned_deg(self) -> float: ...
