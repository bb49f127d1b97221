"""A Fleet as one shard of a larger fleet: ``Fleet(n, first_index=, fleet_size=)``.

Four shards ``Fleet(256, first_index=256 k, fleet_size=1024)`` side by side must be the local
``Fleet(1024)``, bit for bit: spawn slots, gust seeds and worlds follow the global aircraft index
(crates/pfc-py/src/fleet_shard.rs). What ``pfc.ray.RayFleet`` runs on its actors.
"""

from __future__ import annotations

import numpy as np
import pytest

import pfc

N, SHARDS, SEED = 1024, 4, 7
PER = N // SHARDS


def whole() -> pfc.Fleet:
    # 2 threads: max(4 * 2, 1024 / 64) = 16 worlds of 64, the shard layout (any <= 4 threads).
    return pfc.Fleet(n=N, seed=SEED, threads=2)


def shards() -> list[pfc.Fleet]:
    return [
        pfc.Fleet(n=PER, seed=SEED, threads=1, first_index=PER * k, fleet_size=N)
        for k in range(SHARDS)
    ]


def observed(fleets: list[pfc.Fleet]) -> bytes:
    return np.concatenate([f.observations for f in fleets]).tobytes() + np.concatenate(
        [f.signal_array for f in fleets]
    ).tobytes()


def test_shards_have_the_whole_fleets_worlds_and_spawns() -> None:
    w, parts = whole(), shards()
    assert w.world_sizes == (64,) * 16
    assert [p.world_sizes for p in parts] == [(64,) * 4] * 4
    assert (parts[2].first_index, parts[2].fleet_size, w.fleet_size) == (512, N, None)
    spawns = np.concatenate([p.spawn_positions for p in parts])
    assert spawns.tobytes() == w.spawn_positions.tobytes()
    # The grid of 1024 is 32 x 32, 50 m apart: aircraft 512 (shard 2's first) starts row 16,
    # column 0, at x = -15.5 * 50 m, z = -16 * 50 m.
    assert parts[2].spawn_positions[0, [0, 2]].tolist() == [-775.0, -800.0]
    assert observed(parts) == observed([w])


def test_shards_fly_and_roll_bit_identically_through_resets() -> None:
    w, parts = whole(), shards()
    flying = np.arange(0, N, 2)
    w.trim(airspeed=45.0, altitude=300.0, indices=flying)
    for k, p in enumerate(parts):
        mine = flying[(flying >= PER * k) & (flying < PER * (k + 1))] - PER * k
        p.trim(airspeed=45.0, altitude=300.0, indices=mine)
    controls = w.controls.copy()
    controls[1::2, 3] = 0.6  # the other half rolls down the runway
    controls[1::4, 5] = 0.3  # a quarter with a left toe brake: they turn on the ground
    reset_at = {  # at steps 192 and 396 (calls of 12)
        192: np.array([0, 3, 255, 256, 700, 1023]),  # some flying, some rolling, shard ends
        396: np.arange(100, 900, 7),
    }
    resets = 0
    for step in range(0, 600, 12):
        if step in reset_at:
            idx = reset_at[step]
            w.reset(idx)
            controls[idx] = 0.0
            controls[idx, 3] = 0.6  # back on the ground, they roll again
            for k, p in enumerate(parts):
                p.reset(idx[(idx >= PER * k) & (idx < PER * (k + 1))] - PER * k)
            resets += 1
        w.step(controls, n=12)
        for k, p in enumerate(parts):
            p.step(controls[PER * k : PER * (k + 1)], n=12)
        assert observed(parts) == observed([w]), f"differs after step {step + 12}"
    assert resets == 2
    on_ground = w.contacts["on_ground"]
    assert on_ground[1::2].all() and on_ground[np.arange(100, 900, 7)].all()
    assert (w.observations[flying, 1] > 250.0).sum() > 400  # those never reset still fly


def test_reset_with_a_seed_follows_the_global_index() -> None:
    w, parts = whole(), shards()
    w.reset(seed=99)
    for p in parts:
        p.reset(seed=99)
    w.trim(airspeed=50.0, altitude=500.0)
    for p in parts:
        p.trim(airspeed=50.0, altitude=500.0)
    w.step(n=240)  # gusts: each aircraft's phase is that of seed + its global index
    for p in parts:
        p.step(n=240)
    assert observed(parts) == observed([w])


def test_a_shard_snapshot_travels_as_bytes() -> None:
    p = shards()[1]
    p.step(n=30)
    data = p.snapshot().to_bytes()
    q = pfc.Fleet(n=PER, seed=0, threads=2, first_index=PER, fleet_size=N)
    q.restore(pfc.Snapshot.from_bytes(data))
    p.step(n=120)
    q.step(n=120)
    assert observed([q]) == observed([p])
    assert repr(q) == (
        "Fleet(aircraft=\"trainer\", n=256, seed=7, dt=0.008333334, threads=2, first_index=256, "
        "fleet_size=1024)"
    )


def test_world_sizes_of_uneven_shards() -> None:
    # A shard boundary inside a world of the whole fleet cuts it (64 + 36, then 28 + 64 + 8).
    assert pfc.Fleet(n=100, fleet_size=N).world_sizes == (64, 36)
    assert pfc.Fleet(n=100, first_index=100, fleet_size=N).world_sizes == (28, 64, 8)
    # 1000 aircraft are 16 worlds: 8 of 63, then 8 of 62 (an even split, as a plain Fleet's).
    assert pfc.Fleet(n=126, fleet_size=1000).world_sizes == (63, 63)
    assert pfc.Fleet(n=124, first_index=876, fleet_size=1000).world_sizes == (62, 62)
    assert pfc.Fleet(n=1000, threads=2).world_sizes == (63,) * 8 + (62,) * 8
    # A plain Fleet's worlds follow its threads: 100 on 2 threads are 8 worlds (4 of 13, 4 of 12).
    assert pfc.Fleet(n=100, threads=2).world_sizes == (13,) * 4 + (12,) * 4


@pytest.mark.parametrize(
    ("kw", "message"),
    [
        (dict(first_index=-1, fleet_size=8), "first_index: must be >= 0, got -1"),
        (dict(first_index=2), "first_index: must be 0 without fleet_size (got 2)"),
        (dict(fleet_size=0), "fleet_size: must be in 1..=1048576 (MAX_FLEET) or None, got 0"),
        (dict(fleet_size=2**21), "fleet_size: must be in 1..=1048576 (MAX_FLEET) or None, got 2097152"),
        (dict(first_index=6, fleet_size=8), "first_index: first_index + n must be <= fleet_size: 6 + 4 = 10 > 8"),
    ],
)
def test_shard_arguments_are_checked(kw: dict[str, int], message: str) -> None:
    with pytest.raises(pfc.ArgumentError) as e:
        pfc.Fleet(n=4, **kw)  # type: ignore[arg-type]
    assert str(e.value).startswith(message)


def test_cut_worlds_measured_bit_identical_on_this_build() -> None:
    """Not a promise of rapier's (docs/python.md, Shards): pinned so that a rapier upgrade that
    couples the bodies of a world shows here. 256 trainers, a third trimmed at 300 m, the rest
    rolling (a quarter braking on one side), 600 steps: shards cut inside a world (100 + 156)
    and plain Fleets with worlds of 64, 32, 8 and 1 all give the same bits."""

    def run(fleets: list[pfc.Fleet]) -> bytes:
        controls = np.zeros((256, 7), np.float32)
        controls[:, 3] = 0.6
        controls[1::4, 5] = 0.3
        first = 0
        for f in fleets:
            mine = np.arange(first, first + f.n)
            f.trim(airspeed=45.0, altitude=300.0, indices=np.nonzero(mine % 3 == 0)[0])
            controls[mine[mine % 3 == 0]] = f.controls[mine[mine % 3 == 0] - first]
            first += f.n
        out = []
        for _ in range(50):
            first = 0
            for f in fleets:
                f.step(controls[first : first + f.n], n=12)
                first += f.n
            out.append(observed(fleets))
        return b"".join(out)

    ref = run([pfc.Fleet(n=256, seed=5, threads=1)])
    cut = [pfc.Fleet(n=100, seed=5, fleet_size=256), pfc.Fleet(n=156, first_index=100, seed=5, fleet_size=256)]
    assert [f.world_sizes for f in cut] == [(64, 36), (28, 64, 64)]
    assert run(cut) == ref
    for threads, size in ((2, 32), (8, 8), (64, 1)):
        plain = pfc.Fleet(n=256, seed=5, threads=threads)
        assert plain.world_sizes[0] == size
        assert run([plain]) == ref
