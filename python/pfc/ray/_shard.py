"""The Ray actor of a ``RayFleet``: one ``pfc.Fleet`` holding one shard of the aircraft.

Every call that changes the shard returns its arrays, ``observations, signal_array, controls,
(steps, time)``, as four separate return values (the driver asks for ``num_returns=4``;
``trim`` puts its trim first, five), so the driver gathers a whole step with one ``ray.get``.
Four values rather than one tuple: Ray sends a return value under 100 KB inside the reply
itself and a larger one through the node's object store, a few more hops. A shard of 1024
trainers answers 53 + 90 + 29 KB, all three inline, where one tuple of 172 KB would not be;
on the loaded 2 cores that halved the round trip of 2 actors (7.5–10 ms to 4–5 ms). Ray
serializes the numpy arrays without a copy on this side (pickle protocol 5, out-of-band buffers)
and the driver copies them into its own preallocated arrays. Controls come back because ``Fleet.step``
clamps them in place, and the driver's ``controls`` must read what the Fleet flew.

The class is plain Python; :mod:`pfc.ray.fleet` wraps it with ``ray.remote`` when it makes the
actors, so importing this module does not import Ray.
"""

from __future__ import annotations

from typing import Any

import numpy as np

import pfc

Arrays = tuple[np.ndarray, np.ndarray, np.ndarray, tuple[int, float]]

#: How many return values each method has (the driver's ``options(num_returns=...)``); the
#: others have one.
RETURNS = {"step": 4, "reset": 4, "set_state": 4, "set_wind": 4, "restore": 4, "trim": 5}


class Shard:
    """Global aircraft ``first_index .. first_index + size`` of a fleet of ``fleet_size``."""

    def __init__(
        self,
        aircraft: Any,
        size: int,
        *,
        first_index: int,
        fleet_size: int,
        seed: int,
        threads: int,
        fleet_kwargs: dict[str, Any],
    ) -> None:
        self.fleet = pfc.Fleet(
            aircraft,
            size,
            seed=seed,
            threads=threads,
            first_index=first_index,
            fleet_size=fleet_size,
            **fleet_kwargs,
        )

    def _arrays(self) -> Arrays:
        f = self.fleet
        return f.observations, f.signal_array, f.controls, (f.steps, f.time)

    def describe(self) -> dict[str, Any]:
        """What the driver reads once: columns, units, the definition, spawn grid, node."""
        import ray

        f = self.fleet
        return {
            "signal_columns": f.signal_columns,
            "signal_units": f.signal_units,
            "definition": f.definition(),
            "spawn_positions": f.spawn_positions,
            "dt": f.dt,
            "ccd": f.ccd,
            "threads": f.threads,
            "node_id": ray.get_runtime_context().get_node_id(),
            "arrays": self._arrays(),
        }

    def node_id(self) -> str:
        import ray

        return str(ray.get_runtime_context().get_node_id())

    def step(self, controls: np.ndarray, n: int) -> Arrays:
        self.fleet.step(controls, n)
        return self._arrays()

    def reset(self, indices: np.ndarray | None, seed: int | None) -> Arrays:
        self.fleet.reset(indices, seed=seed)
        return self._arrays()

    def set_state(self, kwargs: dict[str, Any]) -> Arrays:
        self.fleet.set_state(**kwargs)
        return self._arrays()

    def set_wind(self, wind: np.ndarray, indices: np.ndarray | None) -> Arrays:
        self.fleet.set_wind(wind, indices=indices)
        return self._arrays()

    def trim(self, kwargs: dict[str, Any]) -> tuple[Any, ...]:
        return (self.fleet.trim(**kwargs), *self._arrays())

    def checkpoint(self) -> tuple[bytes, int]:
        """The shard's snapshot as bytes, and their length (the small value the driver waits on)."""
        b = self.fleet.snapshot().to_bytes()
        return b, len(b)

    def restore(self, data: bytes) -> Arrays:
        self.fleet.restore(pfc.Snapshot.from_bytes(data))
        return self._arrays()

    def contacts(self) -> dict[str, Any]:
        return dict(self.fleet.contacts)

    def aircraft_wind(self) -> np.ndarray:
        return self.fleet.aircraft_wind
