"""Property tests of snapshot bytes and a Fleet's shard arguments under hostile input (hypothesis).

``test_fuzz_api.py`` fuzzes argument lists; this file fuzzes the two inputs it leaves out.

- ``pfc.Snapshot.from_bytes`` takes bytes from a file or another process: anything at all. It is
  fed random bytes, random bodies behind a well-formed header, and real snapshots (of a Sim and of
  a Fleet) with a byte flipped, set, cut, inserted or appended, or a field overwritten with a
  hostile value, in the envelope or inside a world's bytes. Half the mutants are *resealed*: their
  length fields and FNV-1a 64 checksums recomputed (the envelope's and the world's, as the format
  in ``crates/pfc-py/src/snapshot_bytes.rs`` and ``crates/pfc-rapier/src/snapshot.rs`` lays them
  out), so that they get past the checksum to the checks behind it. The property: a refusal is a
  ``pfc.SnapshotError`` whose message says what is wrong (one of the refusals the decoder knows,
  matched below); bytes that decode restore into the simulation they came from, or are refused by
  it with a ``SnapshotError`` naming the field that differs, and a restored simulation steps to
  finite observations.
- ``pfc.Fleet(first_index=, fleet_size=)`` with negative, huge and inconsistent values
  (``first_index + n > fleet_size``), floats, None, strings: a refusal is an error that names the
  argument, ``pfc.ArgumentError`` (``.argument`` set) for a bad value, ``TypeError`` or
  ``OverflowError`` for a bad type or an integer past 64 bits (pyo3 names the argument in the
  exception's note, ``while processing 'first_index'``, which a traceback prints).

Anything else fails: ``pfc.InternalError`` (a Rust panic caught at the boundary: the boundary held,
but it is a bug), another exception, or a crash. The examples are derandomized and bounded; the
file takes about 2 s on the 2-core development machine.
"""

from __future__ import annotations

import re
import struct
from typing import Any, Callable

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import pfc

#: The ``draw`` argument of a ``st.composite`` strategy.
Draw = Callable[..., Any]

SETTINGS = settings(
    max_examples=200,
    deadline=None,
    derandomize=True,
    database=None,
    report_multiple_bugs=False,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)

# ---------------------------------------------------------------------------------------------
# The two byte formats (envelope and world): header, FNV-1a 64 checksum
# ---------------------------------------------------------------------------------------------

MAGIC = b"PFCPYSN\x00"
#: Both formats: 8 bytes of magic, a u32 version, a u64 length of what follows up to the
#: checksum; then that body; then a u64 checksum over everything before it.
HEADER_LEN, CHECKSUM_LEN = 20, 8
#: Envelope offsets (snapshot_bytes.rs): the extra count, then the extra values from 86.
EXTRA_COUNT_AT, EXTRA_AT = 78, 86
#: Envelope fields a mutation may overwrite: (offset, struct format).
FIELDS = {
    "kind": (20, "<B"),
    "ccd": (21, "<B"),
    "aircraft": (22, "<Q"),
    "dt": (30, "<f"),
    "fingerprint": (34, "<Q"),
    "seed": (42, "<Q"),
    "first_index": (50, "<Q"),
    "fleet_size": (58, "<Q"),
    "wind x": (66, "<f"),
    "extra count": (78, "<Q"),
}
HOSTILE_U64 = (0, 1, 2, 3, 255, 2**31, 2**32 - 1, 2**63, 2**64 - 1)
HOSTILE_F32 = (0.0, -0.0, float("nan"), float("inf"), -float("inf"), -1.0, 1e-45, 3.4e38)


def fnv1a64(data: bytes) -> int:
    """64-bit FNV-1a (offset basis 0xcbf29ce484222325, prime 0x100000001b3)."""
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def reseal(buf: bytes) -> bytes:
    """``buf`` with its length field and checksum made to fit its body, as the writer would."""
    if len(buf) < HEADER_LEN + CHECKSUM_LEN:
        return buf
    out = bytearray(buf)
    out[12:HEADER_LEN] = struct.pack("<Q", len(out) - HEADER_LEN - CHECKSUM_LEN)
    out[-CHECKSUM_LEN:] = struct.pack("<Q", fnv1a64(bytes(out[:-CHECKSUM_LEN])))
    return bytes(out)


def worlds(env: bytes) -> list[tuple[int, int]]:
    """Where each world's bytes are in a well-formed envelope: [start, stop) ranges."""
    (m,) = struct.unpack_from("<Q", env, EXTRA_COUNT_AT)
    at = EXTRA_AT + 4 * m
    (count,) = struct.unpack_from("<Q", env, at)
    at += 8
    spans = []
    for _ in range(count):
        (length,) = struct.unpack_from("<Q", env, at)
        spans.append((at + 8, at + 8 + length))
        at += 8 + length
    return spans


def test_the_helpers_rebuild_real_bytes() -> None:
    """reseal and worlds agree with the writer: resealing real bytes changes no bit."""
    data = pfc.Fleet(n=2, threads=1).snapshot().to_bytes()
    assert reseal(data) == data
    spans = worlds(data)
    assert len(spans) == 2 and spans[-1][1] == len(data) - CHECKSUM_LEN
    for start, stop in spans:
        world = data[start:stop]
        assert world[:8] != MAGIC and reseal(world) == world
    assert fnv1a64(b"") == 0xCBF29CE484222325 and fnv1a64(b"a") == 0xAF63DC4C8601EC8C


# ---------------------------------------------------------------------------------------------
# Snapshot.from_bytes
# ---------------------------------------------------------------------------------------------

#: Every refusal from_bytes knows, envelope first, then a world's ("world k of W: ..."), after
#: the "snapshot: " every SnapshotError starts with.
REFUSAL = re.compile(
    r"snapshot: (truncated snapshot: expected|oversized snapshot: expected"
    r"|not a pfc snapshot: it starts"
    r"|snapshot format version \d+, expected version"
    r"|corrupted snapshot \(flipped bits\): checksum"
    r"|malformed snapshot: \S"
    r"|world \d+ of \d+: (not a pfc snapshot|snapshot format version|truncated or oversized"
    r"|snapshot checksum mismatch|snapshot payload does not decode: \S"
    r"|an aircraft definition in the snapshot no longer validates: \S))"
)
#: What restore says when the snapshot does not fit the simulation.
MISFIT = re.compile(r"snapshot: (this snapshot|the snapshot's worlds hold)")

SOURCES: dict[str, tuple[Callable[[], Any], bytes]] = {}


def source(kind: str) -> tuple[Callable[[], Any], bytes]:
    """(a maker of the simulation, its snapshot bytes after a few steps): made once per kind."""
    if kind not in SOURCES:

        def make() -> Any:
            sim = pfc.Sim() if kind == "Sim" else pfc.Fleet(n=2, threads=1)
            sim.step(n=3)
            return sim

        SOURCES[kind] = (make, make().snapshot().to_bytes())
    return SOURCES[kind]


def check_bytes(data: bytes, make: Callable[[], Any] | None) -> None:
    """The property: ``data`` is refused with a known reason, or restores and steps finitely."""
    try:
        snap = pfc.Snapshot.from_bytes(data)
    except pfc.SnapshotError as e:
        assert not isinstance(e, pfc.InternalError)
        assert REFUSAL.match(str(e)), f"from_bytes refused with an unknown reason: {e}"
        return
    if make is None:
        return
    sim = make()
    try:
        sim.restore(snap)
    except pfc.SnapshotError as e:
        assert MISFIT.match(str(e)), f"restore refused with an unknown reason: {e}"
        return
    sim.step(n=2)
    for name, value in outputs(sim).items():
        assert np.isfinite(value).all(), f"restored mutated bytes, then stepped to {name} {value}"


def outputs(sim: Any) -> dict[str, Any]:
    """What a caller reads after a step: a Fleet's arrays, a Sim's state and signals."""
    if isinstance(sim, pfc.Fleet):
        return {"observations": sim.observations, "signals": sim.signal_array}
    return {**sim.state, **{k: v for k, v in sim.signals.items()}}


@st.composite
def random_bytes(draw: Draw) -> bytes:
    """Anything, or anything behind the right magic, version, or a whole sealed header."""
    body = draw(st.binary(max_size=120))
    start = draw(st.sampled_from(["none", "magic", "version", "sealed"]))
    if start == "none":
        return body
    if start == "magic":
        return MAGIC + body
    version = struct.pack("<I", draw(st.sampled_from([1, 0, 2, 2**32 - 1])))
    if start == "version":
        return MAGIC + version + body
    return reseal(MAGIC + version + bytes(8) + body + bytes(CHECKSUM_LEN))


@SETTINGS
@given(random_bytes())
def test_from_bytes_refuses_random_bytes(data: bytes) -> None:
    check_bytes(data, None)


@st.composite
def mutants(draw: Draw) -> tuple[str, bytes]:
    """A real snapshot with one change, in the envelope or in one world, resealed or not."""
    kind = draw(st.sampled_from(["Sim", "Fleet"]))
    _, data = source(kind)
    spans = worlds(data)
    where = draw(st.sampled_from(["envelope", "field"] + [f"world {k}" for k in range(len(spans))]))
    seal = draw(st.booleans())
    if where == "field":
        name = draw(st.sampled_from(sorted(FIELDS)))
        at, fmt = FIELDS[name]
        if fmt == "<f":
            value: Any = draw(st.sampled_from(HOSTILE_F32))
        else:
            value = draw(st.sampled_from(HOSTILE_U64)) % (256 if fmt == "<B" else 2**64)
        out = bytearray(data)
        struct.pack_into(fmt, out, at, value)
        return kind, reseal(bytes(out)) if seal else bytes(out)
    if where == "envelope":
        start, stop = 0, len(data)
    else:
        start, stop = spans[int(where.split()[1])]
    part = mutate(draw, data[start:stop])
    if where != "envelope" and seal:
        part = reseal(part)
        out = bytearray(data[:start] + part + data[stop:])
        struct.pack_into("<Q", out, start - 8, len(part))  # the world's length in the envelope
        return kind, reseal(bytes(out))
    out = data[:start] + part + data[stop:]
    return kind, reseal(out) if seal else out


def mutate(draw: Draw, b: bytes) -> bytes:
    """``b`` with one byte flipped, set, cut, inserted or appended."""
    op = draw(st.sampled_from(["flip", "set", "cut", "insert", "append"]))
    i = draw(st.integers(0, len(b) - 1))
    if op == "flip":
        bit = draw(st.integers(0, 7))
        return b[:i] + bytes([b[i] ^ (1 << bit)]) + b[i + 1 :]
    if op == "set":
        return b[:i] + bytes([draw(st.integers(0, 255))]) + b[i + 1 :]
    if op == "cut":
        return b[:i]
    extra = draw(st.binary(min_size=1, max_size=16))
    return b[:i] + extra + b[i:] if op == "insert" else b + extra


@SETTINGS
@given(mutants())
def test_from_bytes_refuses_or_restores_mutated_snapshots(mutant: tuple[str, bytes]) -> None:
    kind, data = mutant
    make, _ = source(kind)
    check_bytes(data, make)


@pytest.mark.parametrize("data", ["PFCPYSN", None, 7, memoryview(b"PFCPYSN"), [80, 70]])
def test_from_bytes_names_data_for_what_is_not_bytes(data: object) -> None:
    with pytest.raises(pfc.ArgumentError, match="expected bytes or bytearray") as e:
        pfc.Snapshot.from_bytes(data)  # type: ignore[arg-type]
    assert e.value.argument == "data"


# ---------------------------------------------------------------------------------------------
# Fleet(first_index=, fleet_size=)
# ---------------------------------------------------------------------------------------------

#: A shard of this many aircraft (small: each accepted example builds and steps it).
SHARD_N = 2
#: pfc's largest fleet (MAX_FLEET in crates/pfc-py/src/fleet_args.rs): a larger fleet_size is
#: refused.
MAX_FLEET = 1 << 20

SHARD_VALUES = st.one_of(
    st.integers(-3, 8),
    st.sampled_from(
        [-(2**63), -(2**63) - 1, 2**31, MAX_FLEET, MAX_FLEET + 1, 2**63 - 1, 2**63, 2**64]
    ),
    st.integers(),
    st.floats(allow_nan=True),
    st.sampled_from([None, "2", b"2", True, np.int64(3), np.float64(2.0), [2], 2j]),
)

#: pyo3's note on an argument it could not convert: it names the argument.
NAMED = {"while processing 'first_index'", "while processing 'fleet_size'"}


def fits(first_index: object, fleet_size: object) -> bool:
    """Whether the arguments are a shard pfc accepts: two ints with first_index + n <= fleet_size."""
    if fleet_size is None:
        return first_index == 0 and type(first_index) in (int, bool, np.int64)
    if not all(isinstance(v, (int, np.integer)) for v in (first_index, fleet_size)):
        return False
    first, size = int(first_index), int(fleet_size)  # type: ignore[call-overload]
    return 0 <= first and first + SHARD_N <= size <= MAX_FLEET


@SETTINGS
@given(first_index=SHARD_VALUES, fleet_size=SHARD_VALUES)
def test_fleet_shard_arguments(first_index: object, fleet_size: object) -> None:
    try:
        f = pfc.Fleet(
            n=SHARD_N, threads=1, first_index=first_index, fleet_size=fleet_size  # type: ignore[arg-type]
        )
    except pfc.ArgumentError as e:
        assert e.argument in ("first_index", "fleet_size"), e
        assert str(e).startswith(e.argument), e
        assert not fits(first_index, fleet_size), f"refused a fitting shard: {e}"
        return
    except (TypeError, OverflowError) as e:
        notes = getattr(e, "__notes__", [])
        assert NAMED & set(notes), f"{type(e).__name__}({e}) names no argument: notes {notes}"
        return
    assert fits(first_index, fleet_size), f"took first_index={first_index!r} fleet_size={fleet_size!r}"
    assert f.first_index == first_index and f.fleet_size == fleet_size
    f.step(n=2)
    assert np.isfinite(f.observations).all()
