"""``RayFleet``: a ``pfc.Fleet`` whose aircraft are sharded over Ray actors (see :mod:`pfc.ray`)."""

from __future__ import annotations

import logging
import os
import re
from dataclasses import dataclass, field
from collections.abc import Callable
from typing import Any

import numpy as np
import ray
from ray.exceptions import ObjectLostError, RayActorError, RayTaskError

import pfc

from ._layout import Layout, argument_error, positive_int
from ._shard import RETURNS, Arrays, Shard

log = logging.getLogger("pfc.ray")

#: Physics steps between two checkpoints of every shard, by default: 10 s of flight at the
#: default dt of 1/120 s. A lost actor replays at most this many steps of its shard (about as
#: long as they took the first time), and the driver keeps the controls of every call since the
#: last checkpoint (28 bytes per aircraft per call: 2.4 MB for 2048 aircraft in 12-step calls).
DEFAULT_CHECKPOINT_EVERY = 1200

#: Times one call recreates the same shard's actor before it gives up and raises Ray's error: a
#: shard whose fresh actor dies as well, again and again, has a cause that another try will not
#: cure (a node that keeps dying, a worker that cannot import pfc).
MAX_RECOVERIES_PER_CALL = 3


@dataclass(frozen=True)
class RayFleetSnapshot:
    """The exact state of a ``RayFleet``: each shard's ``Snapshot.to_bytes()``, in shard order.

    Plain bytes, so it pickles and can be written to disk; ``RayFleet.restore`` takes it back
    into a RayFleet with the same shards (``bounds``).
    """

    shards: tuple[bytes, ...]
    bounds: tuple[int, ...]
    seed: int
    steps: int
    time: float


@dataclass
class _Checkpoint:
    """Where a shard can be rebuilt from: its bytes (None: a fresh shard) and the log position."""

    data: Any  # ray.ObjectRef of the shard's snapshot bytes, or None
    pos: int  # entries of the call log before it
    seed: int  # the fleet's seed when it was taken (a replacement Fleet is built with it)
    steps: int
    size: Any = None  # ray.ObjectRef of len(data): resolved once the checkpoint is confirmed
    nbytes: int = 0


@dataclass
class _Entry:
    """One call of the log: the actor method and its arguments for each shard it touched."""

    method: str
    calls: dict[int, tuple[Any, ...]] = field(default_factory=dict)


def connect(address: str | None = None) -> None:
    """Join the Ray cluster at ``address`` (or ``RAY_ADDRESS``), else start a local one.

    Nothing happens when Ray is already initialised in this process (the caller's
    ``ray.init(...)`` settings win).
    """
    if ray.is_initialized():
        return
    if address is None and not os.environ.get("RAY_ADDRESS"):
        ray.init(include_dashboard=False, logging_level=logging.WARNING)
    else:
        ray.init(address=address, logging_level=logging.WARNING)


#: An argument entry a Fleet names in an error: ``airspeed[2]``, ``position[0]``.
_ENTRY = re.compile(r"\b(?P<name>[a-z_]+)\[(?P<j>\d+)\]")


def _remote_error(err: RayTaskError, positions: np.ndarray | None = None) -> BaseException:
    """The pfc exception an actor raised (with its attributes), or Ray's own error.

    ``positions`` maps the shard's entries back to the caller's: the shard's ``airspeed[2]`` is
    the caller's ``airspeed[positions[2]]``, in the message and in ``.argument``.
    """
    cause = getattr(err, "cause", None)
    if not isinstance(cause, BaseException):
        return err
    if positions is not None:

        def glob(m: re.Match[str]) -> str:
            j = int(m.group("j"))
            return f"{m.group('name')}[{positions[j]}]" if j < len(positions) else m.group(0)

        if cause.args and isinstance(cause.args[0], str):
            cause.args = (_ENTRY.sub(glob, cause.args[0]), *cause.args[1:])
        arg = getattr(cause, "argument", None)
        if isinstance(arg, str):
            cause.argument = _ENTRY.sub(glob, arg)  # type: ignore[attr-defined]
    return cause


class RayFleet:
    """``n`` aircraft of one type over ``workers`` Ray actors, with the interface of ``pfc.Fleet``.

    Global aircraft ``i`` is flown by the actor of the shard that holds it (:mod:`pfc.ray`), and
    is bit-identical to aircraft ``i`` of ``pfc.Fleet(aircraft, n, seed=seed, ...)``.
    ``threads`` is each worker's Fleet thread count, ``num_cpus`` the CPUs Ray reserves for each
    actor (default: ``threads``), ``checkpoint_every`` the physics steps between shard
    checkpoints, ``address`` the cluster to join (default ``RAY_ADDRESS``, else a local Ray).
    """

    def __init__(
        self,
        aircraft: Any = "trainer",
        n: int = 1024,
        *,
        workers: int,
        seed: int = 0,
        dt: float | None = None,
        threads: int | None = None,
        wind: Any = None,
        ccd: bool = True,
        checkpoint_every: int = DEFAULT_CHECKPOINT_EVERY,
        num_cpus: float | None = None,
        address: str | None = None,
    ) -> None:
        self._closed = True  # until every actor is up
        self._layout = Layout.of(n, workers)
        self._threads = 1 if threads is None else positive_int("threads", threads)
        self.checkpoint_every = positive_int("checkpoint_every", checkpoint_every)
        if num_cpus is None:
            num_cpus = float(self._threads)
        if isinstance(num_cpus, bool) or not isinstance(num_cpus, (int, float)) or not num_cpus >= 0:
            raise argument_error("num_cpus", f"must be a number >= 0, got {num_cpus!r}")
        self._num_cpus = float(num_cpus)
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
            raise argument_error("seed", f"must be an int, got {type(seed).__name__}")
        self._seed = int(seed)
        # A TOML path is read here, once: the workers may be on machines without the file.
        if isinstance(aircraft, (str, os.PathLike)) and str(aircraft) not in pfc.PRESETS:
            aircraft = pfc.aircraft_definition(aircraft)
        self._aircraft = aircraft
        self._fleet_kwargs: dict[str, Any] = {"ccd": bool(ccd)}
        if dt is not None:
            self._fleet_kwargs["dt"] = dt
        if wind is not None:
            self._fleet_kwargs["wind"] = wind
        connect(address)
        self._actor_class = ray.remote(Shard)
        w = self._layout.workers
        self._actors = [self._spawn(k, self._seed) for k in range(w)]
        try:
            infos = ray.get([a.describe.remote() for a in self._actors])
        except RayTaskError as err:
            self._kill_all()
            raise _remote_error(err) from None
        first = infos[0]
        self._signal_columns: tuple[str, ...] = tuple(first["signal_columns"])
        self._signal_units: dict[str, str] = dict(first["signal_units"])
        self._definition: dict[str, Any] = first["definition"]
        self._dt = float(first["dt"])
        self._ccd = bool(first["ccd"])
        self._spawn_positions = np.concatenate([i["spawn_positions"] for i in infos])
        self._spawn_positions.flags.writeable = False
        n = self._layout.n
        obs, sig, ctrl = first["arrays"][:3]
        self._obs = np.zeros((n, obs.shape[1]), dtype=np.float32)
        self._sig = np.zeros((n, sig.shape[1]), dtype=np.float32)
        self._controls = np.zeros((n, ctrl.shape[1]), dtype=np.float32)
        self._obs_view = self._obs.view()
        self._obs_view.flags.writeable = False
        self._sig_view = self._sig.view()
        self._sig_view.flags.writeable = False
        self._signals = {name: self._sig_view[:, j] for j, name in enumerate(self._signal_columns)}
        self._steps = 0
        self._time = 0.0
        self._fill({k: info["arrays"] for k, info in enumerate(infos)})
        self._log: list[_Entry] = []
        self._log_base = 0  # log position of self._log[0]
        self._ckpt = [_Checkpoint(None, 0, self._seed, 0) for _ in range(w)]
        self._pending: list[_Checkpoint | None] = [None] * w
        self._ckpt_steps = 0
        #: Actors recreated so far (after a death, or to undo a call that some shards refused).
        self.recoveries = 0
        self._closed = False

    # -- actors ------------------------------------------------------------------------------

    @staticmethod
    def _submit(actor: Any, method: str, args: tuple[Any, ...]) -> list[Any]:
        """Call ``method`` on ``actor``: the list of its return values' object refs."""
        count = RETURNS.get(method, 1)
        if count == 1:
            return [getattr(actor, method).remote(*args)]
        return list(getattr(actor, method).options(num_returns=count).remote(*args))

    @staticmethod
    def _value(refs: list[Any], values: list[Any]) -> Any:
        return values[0] if len(refs) == 1 else tuple(values)

    def _spawn(self, k: int, seed: int) -> Any:
        lay = self._layout
        return self._actor_class.options(
            num_cpus=self._num_cpus, scheduling_strategy="SPREAD", max_restarts=0
        ).remote(
            self._aircraft,
            lay.size(k),
            first_index=lay.first(k),
            fleet_size=lay.n,
            seed=seed,
            threads=self._threads,
            fleet_kwargs=self._fleet_kwargs,
        )

    def _kill_all(self) -> None:
        for a in self._actors:
            try:
                ray.kill(a, no_restart=True)
            except Exception:  # noqa: BLE001 - already gone is what we want
                pass

    def _rebuild(self, k: int, why: str) -> None:
        """A new actor for shard ``k``: its checkpoint restored and the log since replayed."""
        old = self._actors[k]
        try:
            ray.kill(old, no_restart=True)
        except Exception:  # noqa: BLE001 - a dead actor cannot be killed twice
            pass
        ck = self._ckpt[k]
        self._pending[k] = None  # taken by the dead actor: it may never have been written
        entries = self._log[ck.pos - self._log_base :]
        last_err: BaseException | None = None
        for _ in range(MAX_RECOVERIES_PER_CALL):
            actor = self._spawn(k, ck.seed)
            refs = [actor.node_id.remote()]
            if ck.data is not None:
                refs.append(actor.restore.remote(ck.data))
            replayed = 0
            for e in entries:
                if k in e.calls:
                    refs.extend(self._submit(actor, e.method, e.calls[k]))
                    replayed += 1
            try:
                node = ray.get(refs[0])
                ray.get(refs[-1])  # actor calls run in order: the last done means all done
            except RayActorError as err:
                last_err = err
                continue
            except ObjectLostError as err:
                raise pfc.PfcError(
                    f"RayFleet: shard {k} lost its actor, and its checkpoint of step {ck.steps} "
                    f"is lost too (the node that held it is gone: {type(err).__name__}); the "
                    "shard cannot be rebuilt"
                ) from err
            self._actors[k] = actor
            self.recoveries += 1
            lay = self._layout
            log.warning(
                "shard %d (aircraft %d..%d) %s; new actor on node %s, restored the "
                "checkpoint of step %d and replayed %d calls",
                k, lay.first(k), lay.bounds[k + 1] - 1, why, node[:12], ck.steps, replayed,
            )  # fmt: skip
            return
        assert last_err is not None
        raise last_err

    def _run(
        self,
        method: str,
        calls: dict[int, tuple[Any, ...]],
        *,
        logged: bool,
        positions: dict[int, np.ndarray] | None = None,
    ) -> dict[int, Any]:
        """Call ``method`` on the shards in ``calls`` at once, recover lost actors, gather.

        Returns each shard's result. When some shard refuses the call (a pfc error), the shards
        that took it are rebuilt to the state before it and the first refusal is raised, so a
        refused call leaves the RayFleet as it was, as a refused ``Fleet`` call does.
        ``positions`` (per shard: where its rows came from in the caller's arrays) turns an
        entry an error names back into the caller's (``airspeed[200]``, not the shard's 72).
        """
        if self._closed:
            raise pfc.PfcError("RayFleet: closed; make a new one")
        refs = {k: self._submit(self._actors[k], method, args) for k, args in calls.items()}
        results: dict[int, Any] = {}
        refused: dict[int, BaseException] = {}
        tries = dict.fromkeys(calls, 0)
        while refs:
            try:
                values = ray.get([r for rs in refs.values() for r in rs])
                i = 0
                for k, rs in refs.items():
                    results[k] = self._value(rs, values[i : i + len(rs)])
                    i += len(rs)
                break
            except (RayActorError, RayTaskError):
                pass
            retry: dict[int, list[Any]] = {}
            for k, rs in refs.items():
                try:
                    results[k] = self._value(rs, ray.get(rs))
                except RayTaskError as err:
                    refused[k] = _remote_error(err, None if positions is None else positions[k])
                except RayActorError as err:
                    tries[k] += 1
                    if tries[k] > MAX_RECOVERIES_PER_CALL:
                        raise
                    self._rebuild(k, f"lost its actor ({type(err).__name__})")
                    retry[k] = self._submit(self._actors[k], method, calls[k])
            refs = retry
        for k in results:
            self._confirm(k)
        if refused:
            for k in sorted(results):
                self._rebuild(k, f"is rolled back: another shard refused {method}")
            raise refused[min(refused)]
        if logged:
            self._log.append(_Entry(method, calls))
        return results

    def _each_shard(
        self, method: str, args_of: Callable[[int], tuple[Any, ...]], *, logged: bool
    ) -> dict[int, Any]:
        """``_run`` on every shard, shard ``k`` called with ``args_of(k)``."""
        calls = {k: args_of(k) for k in range(self._layout.workers)}
        return self._run(method, calls, logged=logged)

    def _each_selected(
        self,
        method: str,
        split: dict[int, tuple[np.ndarray, Any]],
        args_of: Callable[[np.ndarray, Any], tuple[Any, ...]],
    ) -> dict[int, Any]:
        """A logged ``_run`` on the shards ``split`` (from ``_selection``) selects aircraft of.

        Shard ``k`` is called with ``args_of(positions, local)``: where its rows sit among the
        caller's K, and its own indices (None for all). An error names the caller's positions.
        No shard selected: no call, no result.
        """
        calls = {k: args_of(pos, local) for k, (pos, local) in split.items()}
        if not calls:
            return {}
        where = {k: pos for k, (pos, _) in split.items()}
        return self._run(method, calls, logged=True, positions=where)

    # -- checkpoints ---------------------------------------------------------------------------

    def _checkpoint(self) -> None:
        """Ask every shard for its snapshot bytes; they stay in the object store, held by refs."""
        pos = self._log_base + len(self._log)
        for k, actor in enumerate(self._actors):
            data, size = actor.checkpoint.options(num_returns=2).remote()
            self._pending[k] = _Checkpoint(data, pos, self._seed, self._steps, size)
        self._ckpt_steps = self._steps

    def _confirm(self, k: int) -> None:
        """Shard ``k`` answered a call made after its pending checkpoint: that one is written."""
        p = self._pending[k]
        if p is None:
            return
        p.nbytes = int(ray.get(p.size))
        self._ckpt[k], self._pending[k] = p, None
        oldest = min(c.pos for c in self._ckpt)
        if oldest > self._log_base:
            del self._log[: oldest - self._log_base]
            self._log_base = oldest

    @property
    def checkpoint_bytes(self) -> int:
        """Bytes of the last confirmed checkpoint of every shard together (0 before the first)."""
        return sum(c.nbytes for c in self._ckpt)

    @property
    def log_length(self) -> int:
        """Calls the driver keeps to replay on a lost shard (since its oldest checkpoint)."""
        return len(self._log)

    # -- arrays --------------------------------------------------------------------------------

    def _fill(self, results: dict[int, Arrays]) -> None:
        """Copy the shards' arrays into the preallocated ``[n, ...]`` ones (none: nothing to do)."""
        if not results:
            return
        lay = self._layout
        if len(results) == lay.workers:
            parts = [results[k] for k in range(lay.workers)]
            np.concatenate([p[0] for p in parts], out=self._obs)
            np.concatenate([p[1] for p in parts], out=self._sig)
            np.concatenate([p[2] for p in parts], out=self._controls)
        else:
            for k, p in results.items():
                rows = lay.rows(k)
                self._obs[rows], self._sig[rows], self._controls[rows] = p[0], p[1], p[2]
        steps, t = next(iter(results.values()))[3]
        self._steps, self._time = int(steps), float(t)

    def _selection(self, indices: Any) -> tuple[int, dict[int, tuple[np.ndarray, Any]]]:
        """``indices`` -> (K, {shard: (positions among the K, local indices or None for all)}).

        Without ``indices`` the K are all N aircraft, so the positions are the global indices.
        """
        lay = self._layout
        if indices is None:
            return lay.n, {
                k: (np.arange(lay.first(k), lay.bounds[k + 1]), None) for k in range(lay.workers)
            }
        sel = lay.indices(indices)
        return len(sel), dict(lay.split(sel).items())

    @staticmethod
    def _rows_of(argument: str, value: Any, k_rows: int, width: int) -> np.ndarray:
        arr = np.asarray(value)
        if arr.shape != (k_rows, width):
            e = pfc.ShapeError(
                f"{argument}: expected shape ({k_rows}, {width}) (one row per selected aircraft), "
                f"got {arr.shape}"
            )
            e.argument, e.expected, e.got = argument, f"({k_rows}, {width})", str(arr.shape)
            raise e
        return arr

    # -- the Fleet interface -------------------------------------------------------------------

    def step(self, controls: np.ndarray | None = None, n: int = 1) -> None:
        """Fly every aircraft ``n`` steps (with ``controls`` [N, 7] float32, or those in force)."""
        n = positive_int("n", n)
        if controls is not None:
            want = self._controls.shape
            if not isinstance(controls, np.ndarray) or controls.dtype != np.float32 or controls.shape != want:
                got = (
                    f"{controls.dtype} {controls.shape}"
                    if isinstance(controls, np.ndarray)
                    else type(controls).__name__
                )
                e = pfc.ShapeError(f"controls: expected a float32 array of shape {want}, got {got}")
                e.argument, e.expected, e.got = "controls", f"float32 {want}", got
                raise e
            np.copyto(self._controls, controls)
        ctrl = self._controls.copy()  # kept by the log: the caller may write controls in place
        rows = self._layout.rows
        self._fill(self._each_shard("step", lambda k: (ctrl[rows(k)], n), logged=True))
        if self._steps - self._ckpt_steps >= self.checkpoint_every:
            self._checkpoint()

    def reset(self, indices: Any = None, *, seed: int | None = None) -> None:
        """Aircraft back on their grid spots at rest (all, or ``indices``), as ``Fleet.reset``."""
        if indices is None:
            self._fill(self._each_shard("reset", lambda k: (None, seed), logged=True))
        else:
            _, split = self._selection(indices)
            calls = {k: (local, seed) for k, (_, local) in split.items()}
            if seed is not None:  # every shard takes the new seed, whether it resets any or not
                for k in range(self._layout.workers):
                    calls.setdefault(k, (np.zeros(0, dtype=np.int64), seed))
            if not calls:
                return
            self._fill(self._run("reset", calls, logged=True))
        if seed is not None:
            self._seed = int(seed)

    def set_state(
        self,
        *,
        position: Any = None,
        velocity: Any = None,
        attitude: Any = None,
        angular_velocity: Any = None,
        indices: Any = None,
    ) -> None:
        """Teleport the aircraft in ``indices`` (all when omitted): [K, 3] arrays, attitude [K, 4]."""
        k_rows, split = self._selection(indices)
        given = {
            name: self._rows_of(name, v, k_rows, width)
            for name, v, width in (
                ("position", position, 3),
                ("velocity", velocity, 3),
                ("attitude", attitude, 4),
                ("angular_velocity", angular_velocity, 3),
            )
            if v is not None
        }

        def args_of(pos: np.ndarray, local: Any) -> tuple[Any, ...]:
            return ({**{name: a[pos] for name, a in given.items()}, "indices": local},)

        self._fill(self._each_selected("set_state", split, args_of))

    def set_wind(self, wind: Any, *, indices: Any = None) -> None:
        """Each aircraft's own steady wind: 3 floats for all selected, or [K, 3] (m/s)."""
        k_rows, split = self._selection(indices)
        arr = np.asarray(wind)
        per_row = arr.ndim == 2
        if per_row:
            arr = self._rows_of("wind", arr, k_rows, 3)
        self._fill(
            self._each_selected("set_wind", split, lambda pos, local: (arr[pos] if per_row else arr, local))
        )

    def trim(
        self,
        airspeed: Any = 50.0,
        altitude: Any = 1000.0,
        *,
        flaps: float = 0.0,
        flight_path_deg: Any = 0.0,
        indices: Any = None,
    ) -> Any:
        """Trim the aircraft in ``indices`` (all when omitted), as ``Fleet.trim``.

        Returns the trim dict, or a list of K of them (in the order of ``indices``) when any of
        ``airspeed``, ``altitude``, ``flight_path_deg`` is given per aircraft.
        """
        k_rows, split = self._selection(indices)
        values = {"airspeed": airspeed, "altitude": altitude, "flight_path_deg": flight_path_deg}
        per = {}
        for name, v in values.items():
            if np.ndim(v) > 0:
                a = np.asarray(v).reshape(-1)
                if len(a) != k_rows:
                    raise argument_error(
                        name, f"expected one float or {k_rows} (one per selected aircraft), got {len(a)}"
                    )
                per[name] = a
        if not split:  # no aircraft selected: the first shard answers as a Fleet would
            split = {0: (np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64))}

        def args_of(pos: np.ndarray, local: Any) -> tuple[Any, ...]:
            kw = {name: (per[name][pos] if name in per else v) for name, v in values.items()}
            return ({**kw, "flaps": flaps, "indices": local},)

        res = self._each_selected("trim", split, args_of)
        self._fill({k: r[1:] for k, r in res.items()})
        if not per:
            return res[min(res)][0]
        out: list[Any] = [None] * k_rows
        for k, (pos, _) in split.items():  # K trim dicts are K Python objects: one loop over them
            for p, t in zip(pos.tolist(), res[k][0]):
                out[p] = t
        return out

    def snapshot(self) -> RayFleetSnapshot:
        """Every shard's snapshot bytes, fetched to the driver."""
        shards = tuple(data for data, _size in self._gather("checkpoint"))
        return RayFleetSnapshot(shards, self._layout.bounds, self._seed, self._steps, self._time)

    def restore(self, snapshot: RayFleetSnapshot) -> None:
        """Back to ``snapshot`` (from this RayFleet or one with the same shards); also a checkpoint."""
        if not isinstance(snapshot, RayFleetSnapshot):
            raise pfc.SnapshotError(
                f"snapshot: expected a RayFleetSnapshot (RayFleet.snapshot()), got "
                f"{type(snapshot).__name__}"
            )
        if tuple(snapshot.bounds) != self._layout.bounds:
            raise pfc.SnapshotError(
                f"snapshot: its shards {snapshot.bounds} are not this RayFleet's "
                f"{self._layout.bounds} (same n and workers needed)"
            )
        data = [ray.put(b) for b in snapshot.shards]
        self._fill(self._each_shard("restore", lambda k: (data[k],), logged=False))
        self._seed = snapshot.seed
        pos = self._log_base + len(self._log)
        self._ckpt = [
            _Checkpoint(d, pos, snapshot.seed, self._steps, nbytes=len(b))
            for d, b in zip(data, snapshot.shards)
        ]
        self._pending = [None] * self._layout.workers
        self._ckpt_steps = self._steps
        self._log.clear()
        self._log_base = pos

    def _gather(self, method: str) -> list[Any]:
        """``method`` without arguments on every shard, unlogged: the results in shard order."""
        res = self._each_shard(method, lambda k: (), logged=False)
        return [res[k] for k in range(self._layout.workers)]

    @property
    def contacts(self) -> dict[str, Any]:
        """``Fleet.contacts`` of every aircraft, gathered from the shards (new arrays)."""
        parts = self._gather("contacts")
        return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}

    @property
    def aircraft_wind(self) -> np.ndarray:
        """Each aircraft's own wind, float32 [N, 3] m/s (a copy)."""
        return np.concatenate(self._gather("aircraft_wind"))

    @property
    def controls(self) -> np.ndarray:
        """float32 [N, 7], writable: the controls ``step()`` without an argument flies."""
        return self._controls

    @property
    def observations(self) -> np.ndarray:
        """float32 [N, 13] (``OBSERVATION_COLUMNS``), read-only, filled in place by every call."""
        return self._obs_view

    @property
    def signal_array(self) -> np.ndarray:
        """float32 [N, S] in the order of ``signal_columns``, read-only, filled in place."""
        return self._sig_view

    @property
    def signals(self) -> dict[str, np.ndarray]:
        """Signal name -> a column view of ``signal_array``."""
        return self._signals

    @property
    def signal_columns(self) -> tuple[str, ...]:
        return self._signal_columns

    @property
    def signal_units(self) -> dict[str, str]:
        return dict(self._signal_units)

    @property
    def spawn_positions(self) -> np.ndarray:
        return self._spawn_positions

    def definition(self) -> dict[str, Any]:
        return dict(self._definition)

    @property
    def aircraft_count(self) -> int:
        return self._layout.n

    @property
    def n(self) -> int:
        return self._layout.n

    def __len__(self) -> int:
        return self._layout.n

    @property
    def workers(self) -> int:
        return self._layout.workers

    @property
    def shards(self) -> tuple[tuple[int, int], ...]:
        """Each shard's global aircraft range ``(first, stop)``."""
        b = self._layout.bounds
        return tuple((b[k], b[k + 1]) for k in range(len(b) - 1))

    @property
    def actors(self) -> tuple[Any, ...]:
        """The shards' Ray actor handles (today's; a recovery replaces one)."""
        return tuple(self._actors)

    def nodes(self) -> list[str]:
        """The Ray node id each shard's actor runs on."""
        return list(self._gather("node_id"))

    @property
    def threads(self) -> int:
        """Threads of each worker's Fleet."""
        return self._threads

    @property
    def dt(self) -> float:
        return self._dt

    @property
    def seed(self) -> int:
        return self._seed

    @property
    def ccd(self) -> bool:
        return self._ccd

    @property
    def steps(self) -> int:
        return self._steps

    @property
    def time(self) -> float:
        return self._time

    def close(self) -> None:
        """Stop the actors and drop the checkpoints. Ray itself keeps running."""
        if not self._closed:
            self._kill_all()
            self._actors = []
            self._ckpt, self._pending, self._log = [], [], []
            self._closed = True

    def __enter__(self) -> RayFleet:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return (
            f"RayFleet(n={self.n}, workers={self.workers}, shards={self.shards}, "
            f"steps={self._steps})"
        )
