"""pfc on a Ray cluster: ``RayFleet``, a ``pfc.Fleet`` sharded over Ray actors.

Needs the ``ray`` extra (``pip install "pfc[ray]"``, Ray >= 2.50). The guide, with how to run it
on a real cluster and what 64 workers would do, is ``docs/scaling.md``.

**Shards.** ``RayFleet(aircraft, n, workers=W, seed=s)`` cuts the global aircraft indices
``0 .. n - 1`` into W contiguous ranges of whole rapier worlds (64 aircraft; :mod:`._layout`).
Each range is one Ray actor owning a ``pfc.Fleet`` built with ``first_index`` and
``fleet_size``: its aircraft ``i`` takes the spawn slot, gust seed and world of global aircraft
``first_index + i`` of a Fleet of ``n``. So the RayFleet flies bit for bit the numbers of
``pfc.Fleet(aircraft, n, seed=s)`` (tests/python/test_ray.py).

**One call, every actor.** ``step(controls, n)`` slices ``controls`` by shard (numpy views,
no loop over aircraft), sends every slice at once and gathers the answers with one ``ray.get``
on the list of object refs; each answer's observations, signals and controls are concatenated
into the RayFleet's preallocated arrays, which it fills in place like a Fleet. ``reset``,
``trim``, ``set_state`` and ``set_wind`` take global ``indices``; one ``searchsorted`` maps them
to (shard, local index) and only the shards that hold some are called.

**Recovery.** Every ``checkpoint_every`` physics steps, each actor writes its shard's
``Snapshot.to_bytes()`` into Ray's object store; the driver keeps only the object refs, plus a
log of the calls made since (each step's controls, each reset, trim, ...). A checkpoint counts
once the actor has answered a later call. When an actor dies (``RayActorError``: its process or
its node lost), the driver starts a new actor, which Ray places on a live node, restores the
checkpoint into it, replays the logged calls, makes the failed call again and logs one line on
the ``pfc.ray`` logger. The caller sees the observations of an uninterrupted run. Before a
shard's first checkpoint, its start is a fresh Fleet and the log since. A checkpoint lives in
the object store of the node whose actor wrote it, so a lost *node* loses the checkpoints it
held: a shard whose checkpoint is gone cannot be rebuilt, and the call raises ``PfcError``
saying so.

**Refusals.** Bad arguments raise pfc's exceptions naming the argument, as the Fleet's do;
those the driver can check (indices, shapes) before any actor is called. When some shards
refuse a call that others took, the others are rebuilt from their checkpoint, so a refused call
leaves the RayFleet as it was.
"""

from __future__ import annotations

from ._layout import WORLD, Layout
from .fleet import DEFAULT_CHECKPOINT_EVERY, RayFleet, RayFleetSnapshot, connect

__all__ = ["DEFAULT_CHECKPOINT_EVERY", "WORLD", "Layout", "RayFleet", "RayFleetSnapshot", "connect"]
