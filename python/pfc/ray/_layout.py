"""Where each aircraft of a ``RayFleet`` lives: contiguous shards of global indices.

A shard is the range ``first .. stop`` of global aircraft indices that one Ray actor's
``pfc.Fleet`` holds; its local aircraft ``i`` is global aircraft ``first + i``
(``Fleet(first_index=first, fleet_size=n)``). Such a shard groups its aircraft into rapier worlds
as the whole fleet's *shard layout* does: ``n`` split evenly, in index order, into
``W = ceil(n / 64)`` worlds (the first ``n mod W`` of them one aircraft larger; 64 is
:data:`WORLD`, the most a Fleet puts in one world). The shards here are cut on those world
boundaries, so each holds whole worlds and flies bit for bit what a local ``Fleet(n)`` with the
same layout flies, on the ground too, where rapier's contact solver sees every body of a world.
(A local ``Fleet(n, threads=T)`` has that layout when ``4 T <= ceil(n / 64)``: n = 2048 up to
8 threads; crates/pfc-py/src/fleet_shard.rs.)

The worlds are dealt out to the workers as evenly as they go: ``n = 2048`` over 2 workers is
1024 + 1024 (32 worlds of 64), ``n = 300`` over 4 is 120 + 60 + 60 + 60 (5 worlds of 60).

Everything here is numpy on index arrays, without a loop over aircraft: mapping global indices
to shards is one ``searchsorted``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._args import argument_error, positive_int
from ..errors import AircraftIndexError

#: Most aircraft in one rapier world of a ``pfc.Fleet`` (``MAX_AIRCRAFT_PER_WORLD`` in
#: crates/pfc-py/src/fleet_shard.rs): a fleet of n has ``ceil(n / WORLD)`` worlds in its shard
#: layout, and a worker holds at least one.
WORLD = 64


@dataclass(frozen=True)
class Layout:
    """The shards of a fleet of ``n`` aircraft: shard ``k`` is ``bounds[k] .. bounds[k + 1]``."""

    n: int
    bounds: tuple[int, ...]

    @classmethod
    def of(cls, n: int, workers: int) -> Layout:
        """``n`` aircraft over ``workers`` shards of whole worlds (``ArgumentError`` if they do not fit)."""
        n = positive_int("n", n)
        workers = positive_int("workers", workers)
        worlds = -(-n // WORLD)
        if workers > worlds:
            raise argument_error(
                "workers",
                f"must be at most {worlds} for n={n}: each worker holds whole rapier worlds of "
                f"{WORLD} aircraft (ceil(n / {WORLD}) = {worlds}), so that the shards fly "
                f"bit-identically to a local Fleet; got {workers}",
            )
        sizes = np.full(worlds, n // worlds, dtype=np.int64)  # the shard layout's worlds
        sizes[: n % worlds] += 1
        per = np.full(workers, worlds // workers, dtype=np.int64)  # worlds of each worker
        per[: worlds % workers] += 1
        edges = np.concatenate([[0], np.cumsum(sizes)])
        bounds = edges[np.concatenate([[0], np.cumsum(per)])]
        return cls(n, tuple(int(b) for b in bounds))

    @property
    def workers(self) -> int:
        return len(self.bounds) - 1

    def first(self, k: int) -> int:
        return self.bounds[k]

    def size(self, k: int) -> int:
        return self.bounds[k + 1] - self.bounds[k]

    def rows(self, k: int) -> slice:
        """Shard ``k``'s rows of an ``[n, ...]`` array."""
        return slice(self.bounds[k], self.bounds[k + 1])

    def split(self, indices: np.ndarray) -> dict[int, tuple[np.ndarray, np.ndarray]]:
        """Global ``indices`` (checked, int64) -> ``{shard: (positions in indices, local indices)}``.

        Only shards that hold at least one of them appear; the order of ``indices`` is kept within
        each shard, and ``positions`` says where each local index came from.
        """
        shard = np.searchsorted(np.asarray(self.bounds[1:]), indices, side="right")
        out: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        for k in np.unique(shard).tolist():  # one pass per shard, not per aircraft
            pos = np.flatnonzero(shard == k)
            out[k] = (pos, indices[pos] - self.bounds[k])
        return out

    def indices(self, value: Any) -> np.ndarray:
        """An ``indices=`` argument as global int64 indices, checked as ``pfc.Fleet`` checks them.

        Integers in ``0 .. n - 1`` or a boolean mask of length ``n`` (numpy's meaning). A bad one
        raises ``ArgumentError`` / ``AircraftIndexError`` with ``argument == "indices"``.
        """
        try:
            arr = np.asarray(value).reshape(-1)
        except (TypeError, ValueError) as err:
            raise argument_error(
                "indices", "expected a sequence of integers or a boolean mask"
            ) from err
        if arr.dtype.kind == "b":
            if len(arr) != self.n:
                raise argument_error(
                    "indices",
                    f"a boolean mask must have one entry per aircraft ({self.n}), got {len(arr)}",
                )
            return np.flatnonzero(arr).astype(np.int64)
        if arr.size == 0:
            return np.zeros(0, dtype=np.int64)
        if arr.dtype.kind not in "iu":
            raise argument_error("indices", "expected a sequence of integers or a boolean mask")
        bad = np.flatnonzero((arr < 0) | (arr >= self.n))
        if len(bad):
            i = int(arr[bad[0]])
            e = AircraftIndexError(
                f"indices: no aircraft with index {i}; this fleet has {self.n} (0 to {self.n - 1})"
            )
            e.argument = "indices"
            raise e
        return arr.astype(np.int64)
