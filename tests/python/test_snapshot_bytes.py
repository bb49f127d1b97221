"""Portable snapshots: ``Snapshot.to_bytes`` / ``from_bytes``, pickle, files and new processes.

Every comparison is bitwise (``tobytes()``): a snapshot that travels as bytes must continue
exactly as the object it came from, through ground contact (rolling on the runway, where rapier's
contact caches and warm-start impulses matter) and in trimmed flight.
"""

from __future__ import annotations

import pickle
import struct
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import pfc

#: Steps of each bit-identity run: 5 s at 120 Hz.
STEPS = 600

#: The envelope's layout (crates/pfc-py/src/snapshot_bytes.rs): magic 0..8, version 8..12, body
#: length 12..20, then the body, then an 8-byte checksum.
MAGIC = b"PFCPYSN\0"
VERSION = 1


def fleet_setup(fleet: pfc.Fleet) -> np.ndarray:
    """Half the Fleet trimmed at 300 m, half rolling on the runway at 60 % throttle; returns the
    controls to fly with."""
    flying = np.arange(0, fleet.n, 2)
    fleet.trim(airspeed=45.0, altitude=300.0, indices=flying)
    controls = fleet.controls.copy()
    controls[1::2, 3] = 0.6  # throttle of the aircraft on the ground
    return controls


def fleet_run(fleet: pfc.Fleet, controls: np.ndarray, steps: int = STEPS) -> bytes:
    """``steps`` steps of 12, the observations and signals after each, as bytes."""
    out = []
    for _ in range(steps // 12):
        fleet.step(controls, n=12)
        out.append(fleet.observations.tobytes() + fleet.signal_array.tobytes())
    return b"".join(out)


def sim_run(sim: pfc.Sim, steps: int = STEPS) -> bytes:
    out = []
    for _ in range(steps // 12):
        sim.step(12)
        s = sim.state
        out.append(b"".join(np.asarray(s[k]).tobytes() for k in ("position", "velocity", "attitude", "angular_velocity")))
        out.append(np.array(list(sim.signals.values())).tobytes())
    return b"".join(out)


def rolling_sim() -> pfc.Sim:
    """Two trainers: one on the runway at 60 % throttle, one trimmed at 300 m."""
    sim = pfc.Sim(seed=3)
    sim.add_aircraft(position=[20.0, 300.0, 0.0])
    sim.trim(airspeed=45.0, altitude=300.0, aircraft=1)
    sim.set_controls(throttle=0.6)
    sim.step(30)
    return sim


def test_sim_bytes_round_trip_is_bit_identical() -> None:
    sim = rolling_sim()
    snap = sim.snapshot()
    data = snap.to_bytes()
    assert data[:8] == MAGIC and struct.unpack_from("<I", data, 8)[0] == VERSION
    assert struct.unpack_from("<Q", data, 12)[0] == len(data) - 28  # body: all but 20 + 8
    loaded = pfc.Snapshot.from_bytes(data)
    assert loaded.to_bytes() == data  # a byte-exact round trip
    assert (loaded.kind, loaded.aircraft_count, loaded.steps) == ("Sim", 2, 30)
    assert loaded.time == snap.time == 30 * float(np.float32(1 / 120))  # dt is float32
    assert pfc.Snapshot.from_bytes(bytearray(data)).to_bytes() == data
    sim.restore(snap)
    from_object = sim_run(sim)
    sim.restore(loaded)
    assert sim_run(sim) == from_object


def test_pickle_goes_through_the_bytes() -> None:
    fleet = pfc.Fleet(n=8, seed=5)
    controls = fleet_setup(fleet)
    fleet.step(controls, n=24)
    snap = fleet.snapshot()
    reduced = snap.__reduce__()
    assert reduced[0] == pfc.Snapshot.from_bytes and reduced[1] == (snap.to_bytes(),)
    copy = pickle.loads(pickle.dumps(snap))
    assert copy.to_bytes() == snap.to_bytes()
    assert repr(copy) == repr(snap) == "Snapshot(kind='Fleet', time=0.200, steps=24, aircraft=8)"
    fleet.restore(snap)
    expected = fleet_run(fleet, controls)
    fleet.restore(copy)
    assert fleet_run(fleet, controls) == expected


CHILD = textwrap.dedent(
    """
    import sys
    import numpy as np
    import pfc
    sys.path.insert(0, {tests!r})
    from test_snapshot_bytes import fleet_run, sim_run
    snap = pfc.Snapshot.from_bytes(open({path!r}, "rb").read())
    if snap.kind == "Fleet":
        fleet = pfc.Fleet(n=snap.aircraft_count, seed=0, threads=2)
        fleet.restore(snap)
        out = fleet_run(fleet, fleet.controls.copy())
    else:
        sim = pfc.Sim()
        sim.add_aircraft()
        sim.restore(snap)
        out = sim_run(sim)
    open({path!r} + ".out", "wb").write(out)
    """
)


def continue_in_new_process(tmp_path: Path, snap: pfc.Snapshot) -> bytes:
    """Write `snap` to a file, restore it in a new interpreter into a fresh Sim or Fleet, fly
    STEPS steps there; the run's bytes."""
    path = tmp_path / "checkpoint.pfcsnap"
    path.write_bytes(snap.to_bytes())
    code = CHILD.format(tests=str(Path(__file__).parent), path=str(path))
    subprocess.run([sys.executable, "-c", code], check=True, timeout=300)
    return (tmp_path / "checkpoint.pfcsnap.out").read_bytes()


def test_fleet_checkpoint_continues_in_a_new_process(tmp_path: Path) -> None:
    fleet = pfc.Fleet(n=64, seed=11, threads=2)
    controls = fleet_setup(fleet)
    fleet.step(controls, n=60)  # the rolling half is on its wheels, contact caches warm
    snap = fleet.snapshot()  # the controls in force are saved with it
    here = fleet_run(fleet, controls)
    there = continue_in_new_process(tmp_path, snap)
    assert len(there) == len(here) == (STEPS // 12) * 64 * (13 + len(fleet.signal_columns)) * 4
    assert there == here
    # The rolling half rolled the whole time: their wheels on the runway, y at gear height.
    assert np.all(fleet.contacts["on_ground"][1::2])
    assert np.all(fleet.observations[0::2, 1] > 250.0)


def test_sim_checkpoint_continues_in_a_new_process(tmp_path: Path) -> None:
    sim = rolling_sim()
    snap = sim.snapshot()
    here = sim_run(sim)
    assert sim.get_contacts(0)["on_ground"]
    assert there_equals(continue_in_new_process(tmp_path, snap), here)


def there_equals(there: bytes, here: bytes) -> bool:
    return len(there) == len(here) > 0 and there == here


def test_restore_into_a_fresh_fleet() -> None:
    a = pfc.Fleet(n=16, seed=2, threads=1)
    controls = fleet_setup(a)
    a.step(controls, n=36)
    a.reset(indices=[3], seed=9)  # the seed is saved too: it is the next reset's
    snap = a.snapshot()
    b = pfc.Fleet(n=16, threads=1)
    with pytest.raises(pfc.SnapshotError, match="another simulation"):
        b.restore(snap)  # an object of another Fleet: almost always a mistake
    b.restore(pfc.Snapshot.from_bytes(snap.to_bytes()))
    assert (b.seed, b.steps, b.time) == (9, 36, a.time)
    assert b.observations.tobytes() == a.observations.tobytes()
    assert b.controls.tobytes() == a.controls.tobytes()
    assert fleet_run(b, controls) == fleet_run(a, controls)
    b.reset()  # seed 9 in both
    a.reset()
    assert fleet_run(b, controls, 120) == fleet_run(a, controls, 120)


def test_restore_puts_the_seed_back() -> None:
    fleet = pfc.Fleet(n=2, seed=4)
    snap = fleet.snapshot()
    fleet.reset(seed=8)
    assert fleet.seed == 8
    fleet.restore(snap)
    assert fleet.seed == 4
    sim = pfc.Sim(seed=1)
    snap = sim.snapshot()
    sim.reset(seed=6)
    sim.restore(snap)
    assert sim.seed == 1


def fleet_bytes(**kw: object) -> bytes:
    return pfc.Fleet(**kw).snapshot().to_bytes()  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("target", "message"),
    [
        (dict(n=5), "this snapshot has 4 aircraft, the Fleet now has 5"),
        (dict(n=4, dt=0.01), "this snapshot was taken with dt = 0.008333334 s, this Fleet has dt = 0.01 s"),
        (dict(n=4, ccd=False), "this snapshot was taken with ccd = True, this Fleet has ccd = False"),
        (
            dict(n=4, wind=[3.0, 0.0, 0.0]),
            "this snapshot was taken with wind = [0.0, 0.0, 0.0] m/s, this Fleet has wind = [3.0, 0.0, 0.0] m/s",
        ),
        (dict(n=4, fleet_size=8), "this snapshot was taken with fleet_size = None, this Fleet has fleet_size = 8"),
        (dict(n=4, aircraft="glider"), "this snapshot's aircraft definitions differ from this Fleet's"),
    ],
)
def test_a_loaded_snapshot_names_what_differs(target: dict[str, object], message: str) -> None:
    loaded = pfc.Snapshot.from_bytes(fleet_bytes(n=4))
    with pytest.raises(pfc.SnapshotError) as e:
        pfc.Fleet(**target).restore(loaded)  # type: ignore[arg-type]
    assert str(e.value).startswith("snapshot: " + message)


def test_a_changed_definition_is_refused() -> None:
    d = pfc.aircraft_definition("trainer")
    same = pfc.Snapshot.from_bytes(pfc.Fleet(d, n=2).snapshot().to_bytes())
    pfc.Fleet("trainer", n=2).restore(same)  # a dict equal to the preset: the same aircraft
    d["mass"] = d["mass"] * 1.01
    with pytest.raises(pfc.SnapshotError, match="aircraft definitions differ"):
        pfc.Fleet(d, n=2).restore(same)


def test_kinds_and_shards_are_checked() -> None:
    sim_snap = pfc.Snapshot.from_bytes(pfc.Sim().snapshot().to_bytes())
    with pytest.raises(pfc.SnapshotError, match="taken of a Sim, it cannot be restored into a Fleet"):
        pfc.Fleet(n=1).restore(sim_snap)
    shard = pfc.Snapshot.from_bytes(fleet_bytes(n=64, first_index=64, fleet_size=256))
    with pytest.raises(pfc.SnapshotError, match="first_index = 64, this Fleet has first_index = 128"):
        pfc.Fleet(n=64, first_index=128, fleet_size=256).restore(shard)
    pfc.Fleet(n=64, first_index=64, fleet_size=256, threads=1).restore(shard)
    # A plain Fleet's worlds follow its threads: 100 aircraft on 1 thread are 4 worlds of 25.
    one = pfc.Snapshot.from_bytes(fleet_bytes(n=100, threads=1))
    with pytest.raises(pfc.SnapshotError, match=r"worlds hold \[25, 25, 25, 25\] aircraft, this Fleet's \[13, "):
        pfc.Fleet(n=100, threads=2).restore(one)


def flip(data: bytes, offset: int, bit: int = 0) -> bytes:
    b = bytearray(data)
    b[offset] ^= 1 << bit
    return bytes(b)


def refusal(data: bytes | bytearray) -> str:
    with pytest.raises(pfc.SnapshotError) as e:
        pfc.Snapshot.from_bytes(data)
    return str(e.value)


def test_refuses_another_magic_or_version() -> None:
    data = fleet_bytes(n=2)
    assert refusal(b"PNG\r\n\x1a\n\0" + data[8:]) == (
        'snapshot: not a pfc snapshot: it starts b"PNG\\r\\n\\x1a\\n\\x00", expected b"PFCPYSN\\x00"'
    )
    other = data[:8] + struct.pack("<I", 2) + data[12:]
    assert refusal(other) == (
        "snapshot: snapshot format version 2, expected version 1 (written by another version of pfc)"
    )


def test_refuses_truncated_and_oversized_buffers() -> None:
    data = fleet_bytes(n=2)
    n = len(data)
    assert refusal(data[: n - 1]) == f"snapshot: truncated snapshot: expected {n} bytes, found {n - 1}"
    assert refusal(data[: n // 2]) == f"snapshot: truncated snapshot: expected {n} bytes, found {n // 2}"
    assert refusal(data + b"\0") == f"snapshot: oversized snapshot: expected {n} bytes, found {n + 1}"
    assert refusal(data[:15]) == "snapshot: truncated snapshot: expected at least 28 bytes, found 15"
    assert refusal(b"") == "snapshot: truncated snapshot: expected at least 28 bytes, found 0"


@pytest.mark.parametrize("where", ["kind", "dt", "controls", "world", "checksum"])
def test_refuses_flipped_bits(where: str) -> None:
    data = fleet_bytes(n=2)
    offset = {
        "kind": 20,
        "dt": 30,
        "controls": 86 + 4 * 5,  # aircraft 0's brake_left
        "world": len(data) // 2,  # inside the first or second world's payload
        "checksum": len(data) - 3,
    }[where]
    message = refusal(flip(data, offset, bit=5))
    assert message.startswith("snapshot: corrupted snapshot (flipped bits): checksum (FNV-1a 64) stored 0x")


def test_from_bytes_names_its_argument() -> None:
    with pytest.raises(pfc.ArgumentError, match=r"^data: expected bytes or bytearray .* got str$"):
        pfc.Snapshot.from_bytes("PFCPYSN")  # type: ignore[arg-type]


def test_every_flipped_bit_and_every_truncation_is_refused() -> None:
    """A Sim's snapshot (about 3 kB): a bit flipped in any byte fails the checksum, or the magic,
    version or length check before it; any prefix fails the length check; never an
    InternalError or a snapshot of garbage."""
    data = pfc.Sim().snapshot().to_bytes()
    first_check = {
        range(0, 8): "not a pfc snapshot",
        range(8, 12): "snapshot format version",
        range(12, 20): "snapshot: ",  # a wrong body length: truncated or oversized
    }
    for i in range(len(data)):
        message = refusal(flip(data, i, bit=i % 8))
        expected = next((m for r, m in first_check.items() if i in r), "corrupted snapshot")
        assert expected in message, (i, message)
        if 12 <= i < 20:
            assert "truncated snapshot" in message or "oversized snapshot" in message, (i, message)
    for n in range(len(data)):
        assert "truncated snapshot" in refusal(data[:n]), n
