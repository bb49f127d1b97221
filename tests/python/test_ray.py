"""``pfc.ray.RayFleet`` on a real 2-node Ray cluster, against the local ``pfc.Fleet``.

The cluster is Ray's own multi-node helper, ``ray.cluster_utils.Cluster``: a head node and one
more node of 1 CPU each, as separate raylets on this machine, started once for the module and
shut down (with its processes checked gone) even when a test fails. Every comparison is bit for
bit: ``np.array_equal`` on the float32 arrays seen as uint32, so -0.0 against 0.0 or two NaN
payloads would count as different.
"""

from __future__ import annotations

import functools
import logging
import os
import pickle
import re
import subprocess
import sys
import time
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
import ray
from ray.cluster_utils import Cluster

import pfc
from conftest import REPO
from pfc.ray import RayFleet, RayFleetSnapshot

#: Seconds the cluster's processes get to exit after ``shutdown`` before the test calls them
#: leaked: raylets and workers stop in about a second on an idle machine; 60 leaves room for 2
#: shared, loaded cores.
SHUTDOWN_GRACE_S = 60.0


@pytest.fixture(scope="module")
def cluster() -> Iterator[Cluster]:
    c = Cluster(initialize_head=True, head_node_args={"num_cpus": 1})
    nodes: list[Any] = [c.head_node]
    try:
        nodes.append(c.add_node(num_cpus=1))
        c.wait_for_nodes()
        ray.init(address=c.address)
        yield c
    finally:
        ray.shutdown()
        c.shutdown()
        # Each node's own processes (GCS, raylet, its workers' reaper, ...), polled by pid.
        deadline = time.monotonic() + SHUTDOWN_GRACE_S
        while any(n.any_processes_alive() for n in nodes) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not ray.is_initialized()
        alive = [name for n in nodes for name, _ in n.live_processes()]
        assert not alive, f"the Ray cluster left processes running: {alive}"


def bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float32).view(np.uint32)


def assert_same(local: pfc.Fleet, remote: RayFleet, when: str) -> None:
    for name in ("observations", "signal_array", "controls"):
        a, b = getattr(local, name), getattr(remote, name)
        assert a.shape == b.shape, (when, name)
        if not np.array_equal(bits(a), bits(b)):
            rows = np.flatnonzero((bits(a) != bits(b)).any(axis=1))
            raise AssertionError(f"{when}: {name} differ in aircraft {rows[:10].tolist()}")
    assert (local.steps, local.time) == (remote.steps, remote.time), when


def both(local: pfc.Fleet, remote: RayFleet, method: str, *args: Any, **kwargs: Any) -> Any:
    """Call ``method`` on both; the results (trim dicts) must be equal too."""
    a = getattr(local, method)(*args, **kwargs)
    b = getattr(remote, method)(*args, **kwargs)
    assert a == b, method
    return a


def controls_at(base: np.ndarray, call: int) -> np.ndarray:
    """The trim controls with a small per-aircraft wobble of pitch and roll (numpy, no loop)."""
    n = len(base)
    phase = np.arange(n) * 0.37 + call * 0.21
    c = base.copy()
    c[:, 0] += np.float32(0.05) * np.sin(phase).astype(np.float32)
    c[:, 1] += np.float32(0.10) * np.cos(phase).astype(np.float32)
    c[:, 3] = 0.8
    return c


def wait_dead(actor: Any) -> None:
    """Until ``actor`` answers with ``RayActorError``: ``ray.kill`` returns before it dies."""
    deadline = time.monotonic() + SHUTDOWN_GRACE_S
    while time.monotonic() < deadline:
        try:
            ray.get(actor.node_id.remote())  # reads nothing of the fleet
        except ray.exceptions.RayActorError:
            return
        time.sleep(0.05)
    raise AssertionError("the killed actor still answers")


def fly(local: pfc.Fleet, remote: RayFleet, calls: int, *, kill_at: int | None = None) -> None:
    """``calls`` calls of 12 steps (600 steps for 50), with trims, resets and teleports between.

    Aircraft reset to the grid sit on the ground with the throttle at 0.8: they roll, so the
    contacts of each rapier world are in play as well as flight.
    """
    n = local.aircraft_count
    rng = np.random.default_rng(5)
    base = np.asarray(local.controls).copy()
    for call in range(calls):
        if kill_at is not None and call == kill_at:
            victim = remote.actors[1]
            ray.kill(victim, no_restart=True)
            wait_dead(victim)
        if call == 8:
            both(local, remote, "reset", indices=rng.choice(n, size=n // 5, replace=False))
        if call == 15:
            sel = np.flatnonzero(rng.random(n) < 0.3)
            speeds = 45.0 + 10.0 * rng.random(len(sel))
            both(local, remote, "trim", airspeed=speeds, altitude=900.0, indices=sel)
            base[sel] = local.controls[sel]
        if call == 18:  # a partial reset with a new seed: every shard takes the seed
            both(local, remote, "reset", indices=[5, n - 1], seed=21)
            assert remote.seed == local.seed == 21
        if call == 22:
            mask = rng.random(n) < 0.25
            both(local, remote, "set_wind", rng.normal(0.0, 4.0, (int(mask.sum()), 3)), indices=mask)
        if call == 28:
            sel = rng.choice(n, size=7, replace=False)
            pos = local.observations[sel, 0:3] + np.array([0.0, 50.0, 0.0], dtype=np.float32)
            both(local, remote, "set_state", position=pos, indices=sel)
        if call == 35:
            t = both(local, remote, "trim", airspeed=55.0, altitude=1200.0, flight_path_deg=0.5)
            assert 0.0 < t["throttle"] <= 1.0
            base[:] = local.controls
        c = controls_at(base, call)
        local.step(c, n=12)
        remote.step(c, n=12)
        assert_same(local, remote, f"call {call}")


#: 5 worlds of 60 (the even split of 300 into ceil(300 / 64) worlds): 120 + 60 + 60 + 60 over 4
#: workers, 180 + 120 over 2. The local Fleet on 1 thread has the same 5 worlds (4 per thread at
#: least, 5 needed), so the aircraft on the ground roll with the same world-mates too.
N = 300


def test_shards_are_whole_worlds() -> None:
    from pfc.ray import Layout

    assert Layout.of(N, 4).bounds == (0, 120, 180, 240, 300)
    assert Layout.of(N, 2).bounds == (0, 180, 300)
    assert Layout.of(2048, 2).bounds == (0, 1024, 2048)
    # 16 worlds: 8 of 63 then 8 of 62, 4 to each worker.
    assert Layout.of(1000, 4).bounds == (0, 252, 504, 752, 1000)
    lay = Layout.of(N, 4)
    split = lay.split(np.array([299, 0, 130, 127, 5]))
    assert {k: (p.tolist(), loc.tolist()) for k, (p, loc) in split.items()} == {
        0: ([1, 4], [0, 5]),
        1: ([2, 3], [10, 7]),
        3: ([0], [59]),
    }


@pytest.mark.parametrize("workers", [2, 4])
def test_bit_identical_to_the_local_fleet(cluster: Cluster, workers: int) -> None:
    local = pfc.Fleet("trainer", N, seed=7, threads=1)
    # Two actors on each 1-CPU node when there are 4: each asks for half a CPU.
    with RayFleet("trainer", N, workers=workers, seed=7, num_cpus=2 / workers) as remote:
        assert remote.shards[0] == (0, 120 if workers == 4 else 180)
        assert len(set(remote.nodes())) == 2  # SPREAD: both nodes hold shards
        assert_same(local, remote, "new")
        assert np.array_equal(local.spawn_positions, remote.spawn_positions)
        both(local, remote, "trim", airspeed=50.0, altitude=800.0)
        fly(local, remote, 50)
        assert local.steps == 600
        both(local, remote, "reset", seed=11)
        assert_same(local, remote, "full reset with a new seed")
        theirs = remote.contacts
        for key, value in local.contacts.items():
            assert np.array_equal(np.asarray(value), theirs[key], equal_nan=True), key
        assert np.array_equal(local.aircraft_wind, remote.aircraft_wind)


def test_a_killed_actor_is_recovered(cluster: Cluster, caplog: pytest.LogCaptureFixture) -> None:
    local = pfc.Fleet("trainer", 256, seed=3, threads=1)
    with RayFleet("trainer", 256, workers=2, seed=3, checkpoint_every=60) as remote:
        both(local, remote, "trim", airspeed=50.0, altitude=800.0)
        before = remote.actors[1]
        with caplog.at_level(logging.WARNING, logger="pfc.ray"):
            # Checkpoints at steps 60, 120, ... (every 5 calls); the kill at call 12 (step 144)
            # is after the reset of call 8 and the checkpoint of step 120, so the replay holds
            # the 2 calls since it.
            fly(local, remote, 20, kill_at=12)
        assert remote.recoveries == 1
        assert remote.actors[1] is not before
        lines = [r.getMessage() for r in caplog.records if r.name == "pfc.ray"]
        assert len(lines) == 1, lines
        assert "shard 1 (aircraft 128..255) lost its actor" in lines[0]
        assert "checkpoint of step 120 and replayed 2 calls" in lines[0]
        assert remote.checkpoint_bytes > 0
        assert set(remote.nodes()) <= {n["NodeID"] for n in ray.nodes() if n["Alive"]}


def test_a_refused_call_leaves_the_fleet_as_it_was(cluster: Cluster) -> None:
    local = pfc.Fleet("trainer", 256, seed=1, threads=1)
    with RayFleet("trainer", 256, workers=2, seed=1) as remote:
        both(local, remote, "trim", airspeed=50.0, altitude=800.0)
        both(local, remote, "step", n=12)
        speeds = np.full(256, 50.0)
        speeds[200] = -5.0  # shard 1 refuses it; shard 0 took its part and is rolled back
        with pytest.raises(pfc.ArgumentError) as err:
            remote.trim(airspeed=speeds, altitude=800.0)
        # The shard's entry 72 is the caller's 200, in the message and in .argument.
        assert err.value.argument == "airspeed[200]" and "airspeed[200]" in str(err.value)
        assert remote.recoveries == 1
        assert_same(local, remote, "after the refused trim")
        both(local, remote, "step", n=12)
        assert_same(local, remote, "a step after it")


def test_snapshot_restore_and_pickle(cluster: Cluster) -> None:
    with RayFleet("trainer", 128, workers=2, seed=2, num_cpus=0.5) as remote:
        remote.trim(airspeed=50.0, altitude=800.0)
        remote.step(n=24)
        snap = pickle.loads(pickle.dumps(remote.snapshot()))
        assert isinstance(snap, RayFleetSnapshot) and snap.steps == 24
        remote.step(n=36)
        first = remote.observations.copy()
        remote.restore(snap)
        assert remote.steps == 24
        remote.step(n=36)
        assert np.array_equal(bits(first), bits(remote.observations))
        with RayFleet("trainer", 192, workers=2, num_cpus=0.5) as other:
            with pytest.raises(pfc.SnapshotError, match="shards"):
                other.restore(snap)


def test_bad_arguments_name_the_argument(cluster: Cluster) -> None:
    cases: list[tuple[dict[str, Any], str, str]] = [
        (dict(n=128, workers=0), "workers", ">= 1"),
        (dict(n=128, workers=3), "workers", "at most 2"),
        (dict(n=0, workers=1), "n", ">= 1"),
        (dict(n=64, workers=1, checkpoint_every=0), "checkpoint_every", ">= 1"),
        (dict(n=64, workers=1, threads=0), "threads", ">= 1"),
    ]
    for kwargs, argument, words in cases:
        with pytest.raises(pfc.ArgumentError, match=words) as err:
            RayFleet("trainer", **kwargs)
        assert err.value.argument == argument
    with RayFleet("trainer", 128, workers=2) as remote:
        with pytest.raises(pfc.AircraftIndexError) as err:
            remote.reset(indices=[3, 127, 400])
        assert err.value.argument == "indices" and "400" in str(err.value)
        with pytest.raises(pfc.ShapeError) as err:
            remote.step(np.zeros((128, 3), dtype=np.float32))
        assert err.value.argument == "controls"
        with pytest.raises(pfc.ShapeError) as err:
            remote.set_wind(np.zeros((5, 3)), indices=[1, 2])
        assert err.value.argument == "wind"
        assert remote.recoveries == 0
    with pytest.raises(pfc.PfcError, match="closed"):
        remote.step()


def test_the_vector_env_on_ray_is_the_local_one(cluster: Cluster) -> None:
    from pfc.gym import FixedWingVectorEnv

    envs = [
        # Truncated after 25 actions: the 60 steps cross two autoresets of every sub-env.
        FixedWingVectorEnv(128, threads=1, max_episode_steps=25),
        FixedWingVectorEnv(
            128, max_episode_steps=25, backend=functools.partial(RayFleet, workers=2, num_cpus=0.5)
        ),
    ]
    try:
        assert isinstance(envs[1].fleet, RayFleet)
        rng = np.random.default_rng(0)
        out = [env.reset(seed=3)[0] for env in envs]
        assert np.array_equal(out[0], out[1])
        ended = 0
        for _ in range(60):
            a = rng.uniform(-1.0, 1.0, (128, 4)).astype(np.float32)
            steps = [env.step(a) for env in envs]
            for x, y in zip(steps[0][:4], steps[1][:4]):
                assert np.array_equal(x, y)
            ended += int((steps[0][2] | steps[0][3]).sum())
        assert ended == 2 * 128
    finally:
        for env in envs:
            env.close()


def test_train_es_runs_on_the_cluster(cluster: Cluster) -> None:
    """``train_es.py --ray`` joins the cluster through RAY_ADDRESS (a separate driver process),
    and learns what the local run learns: the same held-out returns to the printed digit."""
    args = ["--generations", "2", "--eval-episodes", "128", "--no-plot"]
    outs = []
    for extra in (["--ray", "--workers", "2"], []):
        r = subprocess.run(
            [sys.executable, "examples/python/train_es.py", *extra, *args],
            cwd=REPO, env=dict(os.environ, RAY_ADDRESS=cluster.address),
            capture_output=True, text=True, timeout=600, check=False,
        )  # fmt: skip
        assert r.returncode == 0, r.stdout + r.stderr
        outs.append(r.stdout)
    assert "on Ray: 2 workers" in outs[0] and "on Ray" not in outs[1]
    held_out = [re.search(r"held-out return (\S+) -> (\S+);", o) for o in outs]
    assert held_out[0] and held_out[1], outs
    assert held_out[0].groups() == held_out[1].groups()


def test_the_figures_of_scaling_md() -> None:
    """docs/scaling.md's bytes per aircraft: the arrays' widths and a real checkpoint's size."""
    doc = (REPO / "docs" / "scaling.md").read_text()
    fleet = pfc.Fleet("trainer", 2048, threads=1)
    fleet.trim(airspeed=50.0, altitude=1000.0)
    fleet.step(n=12)
    out = fleet.controls.shape[1] * 4
    back = (fleet.observations.shape[1] + fleet.signal_array.shape[1] + fleet.controls.shape[1]) * 4
    assert (out, back) == (28, 168)
    assert "| 28 |" in doc and "| 168 |" in doc and "| 196, i.e. 16.3 per aircraft-step" in doc
    per_aircraft = len(fleet.snapshot().to_bytes()) / 2048
    assert round(per_aircraft) == 2462
    assert "2 462 bytes per" in doc
