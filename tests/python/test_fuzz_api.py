"""Property tests of the public Python API under hostile arguments (hypothesis).

Every entry point (``pfc.Sim`` and each of its methods and properties, ``pfc.Fleet`` likewise,
``pfc.Pilot``, the free functions, definitions given as dicts or TOML files, presets, snapshots)
is called with arguments drawn from what a caller could pass by mistake or on purpose: wrong
types, None, NaN and ±inf, subnormal and huge floats, integers past 2**64, negative sizes,
objects whose ``__float__`` or ``__index__`` lie or raise, numpy arrays of the wrong dtype, shape,
byte order or memory order, read-only arrays, and views aliasing the Fleet's own arrays. The
property, for every call:

- it raises ``pfc.PfcError``, ``TypeError`` or ``OverflowError`` (or the caller's own exception,
  ``Boom`` here, raised by a hostile argument's dunder method), and the object is then bit for bit
  what it was: state, observations, signals, controls, health, time; or
- it returns, and every state, observation, signal and returned number is finite.

Anything else fails: another exception (pyo3's ``PanicException``, a ``RuntimeError``, a
``MemoryError``, a ``ValueError`` from numpy) or a crash. ``pfc.InternalError`` fails too: it is a
Rust panic caught at the boundary, so the boundary held, but it is a bug all the same.

Inputs that could kill the interpreter (self-containing and deeply nested containers, sequences
claiming 10**12 items, an endless file) and calls that must stop on Ctrl-C run in child processes,
one per case, so that a crash fails that case only. The children run two at a time while the
in-process properties run; one that passes takes about 0.15 s of CPU time.

The examples are derandomized (the same inputs on every run, no example database) and bounded
(``max_examples``) so that the file stays well under a minute of CPU time.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import copy
import functools
import inspect
import math
import operator
import os
import pickle
import signal
import struct
import subprocess
import sys
import tempfile
import textwrap
import threading
import time
import types
import warnings
from decimal import Decimal
from fractions import Fraction
from pathlib import Path
from typing import Any, Callable, Iterator

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, note, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import array_shapes

import pfc
from conftest import REPO

#: The ``draw`` argument of a ``st.composite`` strategy, or ``DataObject.draw``.
Draw = Callable[..., Any]


class Boom(Exception):
    """The caller's own exception, raised by a hostile argument's ``__float__``, ``__len__``, ...

    A binding that calls back into the caller's code lets that code's exception through unchanged,
    as it does for a wind callable; the property accepts it like a ``TypeError``.
    """


#: What a call may raise (``pfc.InternalError`` is excluded separately: a caught panic is a bug).
ALLOWED = (pfc.PfcError, TypeError, OverflowError, Boom)

#: Examples per property (FEW: a third of them, for the properties that cost more per example).
#: An example builds a Sim or a Fleet of a few aircraft and makes up to CALLS calls on it, a few
#: milliseconds: on the 2-core development machine the in-process properties take about 8 s of
#: CPU time in all.
EXAMPLES = 150
CALLS = 8

FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=True,
    database=None,
    report_multiple_bugs=False,  # shrink one failure per property: the run stays short
    suppress_health_check=[
        HealthCheck.too_slow,
        HealthCheck.data_too_large,
        HealthCheck.filter_too_much,
        HealthCheck.large_base_example,
    ],
)
FEW = settings(FUZZ, max_examples=EXAMPLES // 3)

# ---------------------------------------------------------------------------------------------
# The property
# ---------------------------------------------------------------------------------------------


def fingerprint(x: object) -> bytes:
    """Bytes that are equal exactly when ``x`` is bit for bit the same (NaN payloads included)."""
    if isinstance(x, np.ndarray):
        return (
            b"a"
            + str(x.dtype).encode()
            + repr(x.shape).encode()
            + np.ascontiguousarray(x).tobytes()
        )
    if isinstance(x, float):
        return b"f" + struct.pack("<d", x)
    if isinstance(x, dict):
        return b"d" + b"".join(fingerprint(k) + fingerprint(x[k]) for k in sorted(x, key=str))
    if isinstance(x, (list, tuple)):
        return b"l" + b"".join(fingerprint(v) for v in x)
    return b"o" + repr(x).encode()


def capture(obj: object) -> bytes:
    """Everything a rejected call must leave unchanged on ``obj`` (a Sim, a Fleet or a Pilot)."""
    if isinstance(obj, pfc.Sim):
        parts: list[object] = [obj.aircraft_count, obj.steps, obj.time, obj.seed]
        for i in range(obj.aircraft_count):
            parts += [
                obj.get_state(i),
                obj.get_signals(i),
                obj.get_controls(i),
                obj.get_health(i),
                obj.get_surfaces(i),
            ]
        return fingerprint(parts)
    if isinstance(obj, pfc.Fleet):
        return fingerprint(
            [obj.steps, obj.time, obj.seed, obj.observations, obj.controls, obj.signal_array]
        )
    if isinstance(obj, pfc.Pilot):
        return fingerprint([obj.config, obj.phase, obj.turned_deg])
    return b""


def non_finite(x: object, where: str = "") -> list[str]:
    """Where ``x`` (numbers, arrays, dicts, lists) holds a NaN or an infinity."""
    if isinstance(x, (bool, int, str, bytes)) or x is None:
        return []
    if isinstance(x, float):
        return [] if math.isfinite(x) else [f"{where} = {x}"]
    if isinstance(x, np.ndarray):
        if x.dtype.kind not in "fc":
            return []
        bad = ~np.isfinite(x)
        return (
            [f"{where}{list(ix)} = {x[ix]}" for ix in zip(*np.nonzero(bad))][:5]
            if bad.any()
            else []
        )
    if isinstance(x, dict):
        return [p for k, v in x.items() for p in non_finite(v, f"{where}[{k!r}]")]
    if isinstance(x, (list, tuple)):
        return [p for i, v in enumerate(x) for p in non_finite(v, f"{where}[{i}]")]
    return []


def outputs_problems(obj: object) -> list[str]:
    """The non-finite state, observations and signals of ``obj``."""
    if isinstance(obj, pfc.Sim):
        out = non_finite(obj.time, "time")
        for i in range(obj.aircraft_count):
            out += non_finite(obj.get_state(i), f"get_state({i})")
            out += non_finite(obj.get_signals(i), f"get_signals({i})")
            out += non_finite(obj.get_controls(i), f"get_controls({i})")
            out += non_finite(obj.get_health(i), f"get_health({i})")
            out += non_finite(obj.get_surfaces(i), f"get_surfaces({i})")
        return out
    if isinstance(obj, pfc.Fleet):
        return (
            non_finite(obj.time, "time")
            + non_finite(obj.observations, "observations")
            + non_finite(obj.signal_array, "signal_array")
        )
    if isinstance(obj, pfc.Pilot):
        return non_finite(obj.config, "config") + non_finite(obj.turned_deg, "turned_deg")
    return []


def is_allowed(e: BaseException) -> bool:
    return isinstance(e, ALLOWED) and not isinstance(e, pfc.InternalError)


def checked(obj: object, call: Callable[[], Any], what: str = "the call") -> tuple[bool, Any]:
    """Make ``call()`` and check the property on ``obj``; returns (raised, result)."""
    before = capture(obj)
    try:
        with warnings.catch_warnings():  # numpy's casts of hostile values warn; only raising counts
            warnings.simplefilter("ignore", getattr(np, "exceptions", np).ComplexWarning)
            warnings.simplefilter("ignore", RuntimeWarning)
            result = call()
    except BaseException as e:  # noqa: BLE001 - the point is to classify every exception
        if isinstance(e, (KeyboardInterrupt, SystemExit)):
            raise
        if not is_allowed(e):
            raise AssertionError(
                f"{what} raised {type(e).__module__}.{type(e).__qualname__}: {e}"
            ) from e
        assert (
            capture(obj) == before
        ), f"{what} raised {type(e).__name__} ({e}) but changed the state"
        return True, None
    problems = outputs_problems(obj) + non_finite(result, "result")
    assert not problems, f"{what} returned, leaving non-finite outputs: {problems[:5]}"
    return False, result


# ---------------------------------------------------------------------------------------------
# Hostile values
# ---------------------------------------------------------------------------------------------

NAN, INF = float("nan"), float("inf")
F32_MAX = float(np.finfo(np.float32).max)

SPECIAL_FLOATS = (
    0.0,
    -0.0,
    5e-324,
    -5e-324,
    1e-45,
    1e-40,
    1.1754943e-38,
    1e-300,
    0.5,
    1.0,
    -1.0,
    1e6,
    1e30,
    -1e30,
    3.4e38,
    F32_MAX,
    3.4028236e38,
    -3.5e38,
    1e39,
    1e300,
    sys.float_info.max,
    NAN,
    -NAN,
    INF,
    -INF,
)
SPECIAL_INTS = (
    0,
    1,
    -1,
    2,
    3,
    31,
    32,
    33,
    2**31 - 1,
    2**31,
    -(2**31) - 1,
    2**32,
    2**53 + 1,
    2**63 - 1,
    2**63,
    -(2**63),
    -(2**63) - 1,
    2**64 - 1,
    2**64,
    2**127,
    -(2**127),
    2**128,
    10**30,
    2**1000,
)


class FloatLike:
    """An object whose ``__float__`` returns ``v`` (NaN, 1e39, ...)."""

    def __init__(self, v: float) -> None:
        self.v = v

    def __float__(self) -> float:
        return self.v

    def __repr__(self) -> str:
        return f"FloatLike({self.v!r})"


class IndexLike:
    """An object whose ``__index__`` returns ``v``."""

    def __init__(self, v: int) -> None:
        self.v = v

    def __index__(self) -> int:
        return self.v

    def __repr__(self) -> str:
        return f"IndexLike({self.v!r})"


class Raises:
    """An object every protocol of which raises the caller's own exception."""

    def __float__(self) -> float:
        raise Boom("__float__")

    def __index__(self) -> int:
        raise Boom("__index__")

    def __len__(self) -> int:
        raise Boom("__len__")

    def __iter__(self) -> Iterator[float]:
        raise Boom("__iter__")

    def __getitem__(self, i: object) -> float:
        raise Boom("__getitem__")

    def __fspath__(self) -> str:
        raise Boom("__fspath__")

    def __bool__(self) -> bool:
        raise Boom("__bool__")

    def __repr__(self) -> str:
        return "Raises()"


class LyingLength:
    """A sequence that claims ``claimed`` items and has ``len(items)``."""

    def __init__(self, claimed: int, items: list[float]) -> None:
        self.claimed, self.items = claimed, items

    def __len__(self) -> int:
        return self.claimed

    def __getitem__(self, i: int) -> float:
        return self.items[i]

    def __repr__(self) -> str:
        return f"LyingLength({self.claimed}, {self.items})"


class FloatSub(float):
    def __repr__(self) -> str:
        return f"FloatSub({float(self)!r})"


class IntSub(int):
    def __repr__(self) -> str:
        return f"IntSub({int(self)!r})"


def _readonly(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


WEIRD = st.sampled_from(
    [
        None,
        True,
        False,
        "",
        "1",
        "1.0",
        "nan",
        "trainer",
        b"1",
        bytearray(b"1"),
        1j,
        complex(NAN, NAN),
        [],
        (),
        {},
        set(),
        frozenset(),
        object(),
        Ellipsis,
        slice(None),
        range(3),
        Decimal("NaN"),
        Decimal("1e400"),
        Decimal("0.5"),
        Fraction(1, 3),
        Raises(),
        FloatLike(NAN),
        FloatLike(1e39),
        FloatLike(0.5),
        IndexLike(2**70),
        IndexLike(-1),
        IndexLike(1),
        FloatSub(NAN),
        FloatSub(0.25),
        IntSub(2**64),
        IntSub(1),
        np.float32(NAN),
        np.float16(65504),
        np.float64(1e39),
        np.float64(0.5),
        np.int64(-1),
        np.int64(1),
        np.uint64(2**64 - 1),
        np.int8(-128),
        np.bool_(True),
        np.complex64(1j),
        np.str_("x"),
        np.array(1.5),
        np.array([]),
        np.array(NAN),
        np.datetime64("NaT"),
        _readonly(np.zeros(3)),
        LyingLength(3, [1.0]),
        LyingLength(-1, []),
        LyingLength(2**70, []),
        {"x": 1.0},
        [None, None, None],
        [1.0, "2", 3.0],
        [[1.0, 2.0], [3.0]],
    ]
)
FLOATS = st.one_of(st.sampled_from(SPECIAL_FLOATS), st.floats())
INTS = st.one_of(st.sampled_from(SPECIAL_INTS), st.integers())
SCALARS = st.one_of(FLOATS, INTS, WEIRD)


def good_or_hostile(good: st.SearchStrategy) -> st.SearchStrategy:
    """Half well-formed values, so that calls also succeed, half anything."""
    return st.one_of(good, SCALARS)


DTYPES = (
    "float64",
    "float32",
    "float16",
    "int8",
    "int64",
    "uint64",
    "bool",
    "complex128",
    ">f8",
    ">f4",
    "U8",
    "object",
)
LAYOUTS = ("C", "F", "strided", "reversed", "readonly", "broadcast")


def make_array(values: list[float], shape: tuple[int, ...], dtype: str, layout: str) -> np.ndarray:
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        base = np.array(values, dtype=np.float64).reshape(shape)
        a = base.astype(object) if dtype == "object" else base.astype(dtype)
        if layout == "F":
            a = np.asfortranarray(a)
        elif layout == "strided" and a.ndim:
            wide = np.repeat(a, 2, axis=-1)
            a = wide[..., ::2]
        elif layout == "reversed" and a.ndim:
            a = a[::-1].copy()[::-1]
        elif layout == "readonly":
            a.flags.writeable = False
        elif layout == "broadcast" and a.ndim and a.shape[0]:
            a = np.broadcast_to(a[:1], a.shape)
    return a


@st.composite
def hostile_arrays(
    draw: Draw,
    shapes: st.SearchStrategy[tuple[int, ...]] | None = None,
    values: st.SearchStrategy[float] = FLOATS,
) -> np.ndarray:
    shape = draw(
        shapes
        if shapes is not None
        else array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=5)
    )
    size = int(np.prod(shape))
    vals = draw(st.lists(values, min_size=size, max_size=size))
    dtype = draw(st.sampled_from(DTYPES))
    layout = draw(st.sampled_from(LAYOUTS))
    a = make_array(vals, shape, dtype, layout)
    note(f"array dtype={a.dtype} shape={a.shape} layout={layout}")
    return a


def vectors(k: int, good_range: float) -> st.SearchStrategy:
    """A k-vector argument: well-formed ones, wrong lengths and types, hostile arrays."""
    good = st.lists(st.floats(-good_range, good_range), min_size=k, max_size=k)
    return st.one_of(
        good,
        good.map(tuple),
        st.lists(SCALARS, min_size=0, max_size=k + 1),
        st.lists(FLOATS, min_size=k, max_size=k),
        hostile_arrays(st.sampled_from([(k,), (), (0,), (k + 1,), (1, k), (k, 1)])),
        WEIRD,
    )


def runs_long(v: object, limit: int) -> bool:
    """True for a step count a call would accept and take long over (the Ctrl-C tests cover those)."""
    try:
        i = operator.index(v)  # type: ignore[call-overload]
    except Exception:  # noqa: BLE001 - anything that is not an index is a hostile value, kept
        return False
    return limit < i < 2**63


def step_counts(limit: int) -> st.SearchStrategy:
    return st.one_of(st.integers(0, limit), SCALARS).filter(lambda v: not runs_long(v, limit))


def runs_long_seconds(v: object, limit: float) -> bool:
    try:
        s = float(v)  # type: ignore[arg-type]
    except Exception:  # noqa: BLE001
        return False
    return math.isfinite(s) and limit < s


#: Simulated seconds a `run` may take in-process (longer finite ones are Ctrl-C material).
RUN_SECONDS = 0.2
SECONDS = st.one_of(st.floats(0.0, RUN_SECONDS), SCALARS).filter(
    lambda v: not runs_long_seconds(v, RUN_SECONDS)
)
#: Steps a `step` may take in-process.
STEPS = step_counts(30)

DEFINITIONS = {name: pfc.aircraft_definition(name) for name in pfc.PRESETS}


def leaf_paths(x: object, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every key path into a definition dict, containers included."""
    out = [path] if path else []
    if isinstance(x, dict):
        for k, v in x.items():
            out += leaf_paths(v, (*path, k))
    elif isinstance(x, list):
        for i, v in enumerate(x):
            out += leaf_paths(v, (*path, i))
    return out


FIELD_VALUES = st.one_of(
    SCALARS,
    st.floats(-1e3, 1e3),
    st.sampled_from(
        ["spec", "khan_nahon", "ball", "cuboid", "isa", "linear", "aileron", "flaps", "x"]
    ),
    st.lists(FLOATS, max_size=4),
    st.recursive(
        SCALARS,
        lambda c: st.lists(c, max_size=3) | st.dictionaries(st.text(max_size=3), c, max_size=3),
        max_leaves=6,
    ),
    hostile_arrays(),
)


#: Factors a definition's numbers are scaled by.
SCALES = (0.0, -1.0, 1e-30, 1e-6, 0.01, 0.5, 2.0, 100.0, 1e6, 1e30)


@st.composite
def definitions(draw: Draw) -> dict[str, Any]:
    """A preset's definition dict with up to three fields broken (or merely changed)."""
    d = copy.deepcopy(DEFINITIONS[draw(st.sampled_from(pfc.PRESETS), label="preset")])
    for _ in range(draw(st.integers(0, 3))):
        paths = leaf_paths(d)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = d
        for k in path[:-1]:
            parent = parent[k]
        key, op = path[-1], draw(
            st.sampled_from(
                [
                    "set",
                    "set",
                    "scale",
                    "scale",
                    "delete",
                    "none",
                    "unknown",
                    "tuple",
                    "array",
                    "repeat",
                ]
            )
        )
        old = parent[key]
        if op == "set":
            parent[key] = draw(FIELD_VALUES)
        elif op == "scale" and isinstance(old, (int, float)) and not isinstance(old, bool):
            # Extreme but plausible: what validation lets through must still fly finite.
            parent[key] = type(old)(old * draw(st.sampled_from(SCALES)))
        elif op == "delete":
            del parent[key]
        elif op == "none":
            parent[key] = None
        elif op == "unknown" and isinstance(old, dict):
            old[draw(st.text(max_size=8))] = draw(SCALARS)
        elif op == "tuple" and isinstance(old, list):
            parent[key] = tuple(old)
        elif op == "array" and isinstance(old, list):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                parent[key] = np.array(old, dtype=object)
        elif op == "repeat" and isinstance(old, list):
            parent[key] = old * draw(st.integers(0, 40))
    return d


AIRCRAFT = st.one_of(
    st.sampled_from(pfc.PRESETS),
    st.sampled_from(
        [
            "",
            "TRAINER",
            "cessna",
            "trainer ",
            "nope.toml",
            "/nonexistent/x.toml",
            "/",
            ".",
            "/dev/null",
            "trainer\x00",
            "x" * 5000,
            Path("/nonexistent.toml"),
            Path("."),
            b"trainer",
        ]
    ),
    st.text(max_size=10),
    definitions(),
    WEIRD,
)

# ---------------------------------------------------------------------------------------------
# Calls
# ---------------------------------------------------------------------------------------------


class Ref:
    """An argument made from the object under test when the call is made (a view of its arrays,
    one of its snapshots, ...); ``name`` is what hypothesis prints."""

    def __init__(self, name: str, make: Callable[[Any, dict[str, Any]], Any]) -> None:
        self.name, self.make = name, make

    def __repr__(self) -> str:
        return self.name


class Call:
    """``obj.name(*args, **kwargs)``, or ``getattr(obj, name)`` for a property (``args is None``)."""

    def __init__(
        self, name: str, args: tuple[Any, ...] | None = (), kwargs: dict[str, Any] | None = None
    ) -> None:
        self.name, self.args, self.kwargs = name, args, kwargs or {}

    def __repr__(self) -> str:
        if self.args is None:
            return f".{self.name}"
        parts = [repr(a) for a in self.args] + [f"{k}={v!r}" for k, v in self.kwargs.items()]
        return f".{self.name}({', '.join(parts)})"

    def run(self, obj: Any, ctx: dict[str, Any]) -> Any:
        if self.args is None:
            return getattr(obj, self.name)
        res = lambda v: v.make(obj, ctx) if isinstance(v, Ref) else v  # noqa: E731
        args = [res(a) for a in self.args]
        kwargs = {k: res(v) for k, v in self.kwargs.items()}
        return getattr(obj, self.name)(*args, **kwargs)


def kwargs_of(**params: st.SearchStrategy) -> st.SearchStrategy:
    """Any subset of the given keyword arguments; one time in eight, an unknown one too."""
    optional = st.fixed_dictionaries({}, optional=params)
    return st.one_of(*[optional] * 7, optional.map(lambda d: {**d, "bogus": 1}))


INDEX = good_or_hostile(st.integers(-2, 3))


def call(
    name: str, args: st.SearchStrategy = st.just(()), kwargs: st.SearchStrategy = st.just({})
) -> st.SearchStrategy:
    return st.builds(Call, st.just(name), args, kwargs)


def prop(*names: str) -> st.SearchStrategy:
    return st.sampled_from(names).map(lambda n: Call(n, None))


def snapshot_refs() -> st.SearchStrategy:
    own = st.sampled_from(
        [
            Ref("<its own snapshot, taken at the start>", lambda o, c: c["start"]),
            Ref("<its own snapshot, taken now>", lambda o, c: o.snapshot()),
        ]
    )
    foreign = st.sampled_from(
        [
            Ref("<a snapshot of another Sim>", lambda o, c: c["other_sim"]),
            Ref("<a snapshot of another Fleet>", lambda o, c: c["other_fleet"]),
        ]
    )
    return st.one_of(own, own, foreign, WEIRD)


CONTROL = good_or_hostile(st.floats(-2.0, 2.0))
SIM_CALLS = st.one_of(
    call("step", st.tuples(STEPS)),
    call("step", st.just(()), st.fixed_dictionaries({"n": STEPS})),
    call("run", st.tuples(SECONDS)),
    call(
        "set_controls",
        st.just(()),
        kwargs_of(
            pitch=CONTROL,
            roll=CONTROL,
            yaw=CONTROL,
            throttle=CONTROL,
            flaps=CONTROL,
            aircraft=INDEX,
        ),
    ),
    call("set_controls", st.tuples(CONTROL)),
    call(
        "set_health",
        st.just(()),
        kwargs_of(
            hull=good_or_hostile(st.floats(-0.5, 1.5)),
            destroyed=good_or_hostile(st.booleans()),
            failed_engines=st.one_of(
                st.lists(st.integers(1, 2), max_size=2, unique=True),
                st.lists(good_or_hostile(st.integers(0, 3)), max_size=4),
                hostile_arrays(),
                WEIRD,
            ),
            aircraft=INDEX,
        ),
    ),
    call(
        "set_state",
        st.just(()),
        kwargs_of(
            position=vectors(3, 1e4),
            velocity=vectors(3, 1e3),
            attitude=vectors(4, 1.0),
            angular_velocity=vectors(3, 100.0),
            aircraft=INDEX,
        ),
    ),
    call(
        "trim",
        st.just(()),
        kwargs_of(
            airspeed=good_or_hostile(st.floats(0.0, 150.0)),
            altitude=good_or_hostile(st.floats(-10.0, 5000.0)),
            aircraft=INDEX,
        ),
    ),
    call(
        "trim",
        st.tuples(
            good_or_hostile(st.floats(20.0, 80.0)), good_or_hostile(st.floats(100.0, 2000.0))
        ),
    ),
    call("reset", st.just(()), kwargs_of(seed=good_or_hostile(st.integers(0, 2**64 - 1)))),
    call("reset", st.tuples(SCALARS)),
    call("snapshot"),
    call("restore", st.tuples(snapshot_refs())),
    call(
        "add_aircraft",
        st.tuples(AIRCRAFT),
        kwargs_of(
            position=vectors(3, 1e4),
            velocity=vectors(3, 1e3),
            attitude=vectors(4, 1.0),
            angular_velocity=vectors(3, 10.0),
        ),
    ),
    *[
        call(m, st.one_of(st.just(()), st.tuples(INDEX)))
        for m in (
            "get_controls",
            "get_health",
            "get_signals",
            "get_state",
            "get_surfaces",
            "get_contacts",
            "definition",
        )
    ],
    call("debug_lines", st.one_of(st.just(()), st.tuples(INDEX), st.just((None,)))),
    prop(
        "signals",
        "state",
        "surfaces",
        "controls",
        "time",
        "steps",
        "dt",
        "seed",
        "ccd",
        "aircraft_count",
        "signal_units",
        "contacts",
    ),
)


def sim_setup(draw: Draw) -> pfc.Sim:
    preset = draw(st.sampled_from(pfc.PRESETS), label="preset")
    wind = draw(st.one_of(st.none(), st.tuples(*[st.floats(-20.0, 20.0)] * 3)), label="wind")
    sim = pfc.Sim(
        preset,
        seed=draw(st.integers(0, 5), label="seed"),
        wind=wind,
        ccd=draw(st.booleans(), label="ccd"),
    )
    if draw(st.booleans(), label="trimmed"):
        with contextlib.suppress(pfc.TrimError):  # the glider has no engine to hold level flight
            sim.trim(airspeed=50.0, altitude=500.0)
    if draw(st.booleans(), label="second aircraft"):
        sim.add_aircraft(
            draw(st.sampled_from(pfc.PRESETS)),
            position=(0.0, 300.0, 0.0),
            velocity=(0.0, 0.0, -40.0),
        )
    return sim


def context(obj: Any) -> dict[str, Any]:
    """The snapshots a `restore` call may be handed: its own, another Sim's, another Fleet's."""
    return {
        "start": obj.snapshot(),
        "other_sim": pfc.Sim().snapshot(),
        "other_fleet": pfc.Fleet(n=2).snapshot(),
    }


@FUZZ
@given(st.data())
def test_sim_calls(data: st.DataObject) -> None:
    sim = sim_setup(data.draw)
    ctx = context(sim)
    for _ in range(data.draw(st.integers(1, CALLS), label="calls")):
        c = data.draw(SIM_CALLS, label="call")
        checked(sim, lambda: c.run(sim, ctx), f"sim{c!r}")


@FUZZ
@given(
    aircraft=AIRCRAFT,
    kwargs=kwargs_of(
        seed=good_or_hostile(st.integers(0, 2**64 - 1)),
        dt=st.one_of(st.sampled_from([1 / 120, 1 / 60, 0.1, 1e-3, 1e-40, 0.1000001]), SCALARS),
        wind=st.one_of(st.none(), vectors(3, 50.0)),
        ccd=good_or_hostile(st.booleans()),
    ),
)
def test_sim_constructor(aircraft: object, kwargs: dict[str, Any]) -> None:
    raised, sim = checked(None, lambda: pfc.Sim(aircraft, **kwargs), "pfc.Sim(...)")
    if not raised:
        assert outputs_problems(sim) == []
        checked(sim, lambda: sim.step(3), "sim.step(3)")


# A wind callable's value is read on the first step: a bad one raises WindError after the step
# (the step completes in calm air, as docs/python.md says), so only finiteness is checked here.
@FEW
@given(
    value=st.one_of(vectors(3, 30.0), st.sampled_from([Raises(), FloatLike(NAN)])),
    method=st.booleans(),
)
def test_sim_wind_callable(value: object, method: bool) -> None:
    def wind(position: np.ndarray, time: float) -> object:
        return value

    source = types.SimpleNamespace(wind=wind) if method else wind
    sim = pfc.Sim(wind=source)
    sim.trim(airspeed=50.0, altitude=500.0)
    try:
        sim.step(2)
    except BaseException as e:  # noqa: BLE001
        assert is_allowed(e), f"step with a wind returning {value!r} raised {type(e).__name__}: {e}"
    assert outputs_problems(sim) == []


# ---------------------------------------------------------------------------------------------
# Fleet
# ---------------------------------------------------------------------------------------------


def own(name: str, make: Callable[[Any], Any]) -> Ref:
    return Ref(f"<fleet.{name}>", lambda f, c: make(f))


ALIASES = [
    own("controls", lambda f: f.controls),
    own("controls[:]", lambda f: f.controls[:]),
    own("controls[::-1]", lambda f: f.controls[::-1]),
    own("controls.T", lambda f: f.controls.T),
    own("controls.reshape(-1)", lambda f: f.controls.reshape(-1)),
    own("controls.view(np.int32)", lambda f: f.controls.view(np.int32)),
    own("controls[:, ::-1]", lambda f: f.controls[:, ::-1]),
    own("observations[:, :5]", lambda f: f.observations[:, :5]),
    own("observations[:, 0:3]", lambda f: f.observations[:, 0:3]),
    own("observations[:, 6:10]", lambda f: f.observations[:, 6:10]),
    own("observations[:, 10:13]", lambda f: f.observations[:, 10:13]),
    own("signal_array[:, :5]", lambda f: f.signal_array[:, :5]),
    own("spawn_positions", lambda f: f.spawn_positions),
    own(
        "broadcast_to(controls[0], (N, 5))",
        lambda f: np.broadcast_to(f.controls[0], f.controls.shape),
    ),
    own(
        "as_strided(controls, strides=(0, 4))",
        lambda f: np.lib.stride_tricks.as_strided(f.controls, strides=(0, 4)),
    ),
    own("asfortranarray(controls)", lambda f: np.asfortranarray(f.controls)),
    own("controls.tolist()", lambda f: f.controls.tolist()),
    own("signals['airspeed']", lambda f: f.signals["airspeed"]),
]


@functools.lru_cache(maxsize=None)  # building a strategy costs more than drawing from it
def fleet_controls(n: int) -> st.SearchStrategy:
    values = st.lists(
        good_or_hostile(st.floats(-2.0, 2.0)).filter(lambda v: isinstance(v, float)),
        min_size=5 * n,
        max_size=5 * n,
    )
    right = st.builds(lambda v: np.array(v, dtype=np.float32).reshape(n, 5), values)
    return st.one_of(
        st.none(),
        right,
        st.builds(
            lambda v: np.array(v, dtype=np.float32).reshape(n, 5),
            st.lists(st.floats(-1.0, 1.0, width=32), min_size=5 * n, max_size=5 * n),
        ),
        hostile_arrays(
            st.sampled_from([(n, 5), (n, 4), (5, n), (5 * n,), (n, 5, 1), (0, 5), (n + 1, 5), ()])
        ),
        st.sampled_from(ALIASES),
        WEIRD,
    )


@functools.lru_cache(maxsize=None)  # building a strategy costs more than drawing from it
def fleet_indices(n: int) -> st.SearchStrategy:
    ints = st.lists(good_or_hostile(st.integers(-2, n + 1)), max_size=n + 2)
    return st.one_of(
        st.none(),
        st.lists(st.integers(0, n - 1), max_size=n + 1),
        ints,
        st.lists(st.booleans(), min_size=n, max_size=n).map(np.array),
        st.lists(st.booleans(), min_size=0, max_size=n + 2),
        st.builds(
            lambda v, d: np.array(v).astype(d),
            st.lists(st.integers(0, n - 1), max_size=n),
            st.sampled_from(["int8", "uint8", "int64", "uint64", "float64", "object", "U4"]),
        ),
        hostile_arrays(values=st.integers(-1, n).map(float)),
        st.sampled_from(ALIASES),
        INTS,
        WEIRD,
    )


def row_count(indices: object, n: int) -> int:
    """How many rows ``indices`` selects, when it is well-formed."""
    if indices is None:
        return n
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            a = np.asarray(indices).reshape(-1)
    except Exception:  # noqa: BLE001
        return 0
    return int(a.sum()) if a.dtype.kind == "b" else a.size


@st.composite
def fleet_set_state(draw: Draw, n: int) -> Call:
    kwargs = {}
    indices = draw(fleet_indices(n)) if draw(st.booleans()) else None
    if indices is not None or draw(st.booleans()):
        kwargs["indices"] = indices
    k = row_count(indices, n)
    well_formed = draw(st.booleans(), label="well-formed rows")  # else any row argument may be bad
    for name, width, scale in (
        ("position", 3, 1e4),
        ("velocity", 3, 1e3),
        ("attitude", 4, 1.0),
        ("angular_velocity", 3, 50.0),
    ):
        if draw(st.booleans()):
            rows = st.lists(st.floats(-scale, scale), min_size=k * width, max_size=k * width).map(
                lambda v, k=k, w=width: np.array(v).reshape(k, w)
            )
            good = st.one_of(
                rows, rows.map(lambda a: a.astype(np.float32)), rows.map(np.ndarray.tolist)
            )
            kwargs[name] = draw(
                good
                if well_formed
                else st.one_of(
                    good,
                    st.lists(FLOATS, min_size=k * width, max_size=k * width).map(
                        lambda v, k=k, w=width: np.array(v).reshape(k, w)
                    ),
                    hostile_arrays(
                        st.sampled_from([(k, width), (k, width + 1), (width,), (k + 1, width), ()])
                    ),
                    st.sampled_from(ALIASES),
                    WEIRD,
                )
            )
    return Call("set_state", (), kwargs)


@functools.lru_cache(maxsize=None)  # building a strategy costs more than drawing from it
def fleet_calls(n: int) -> st.SearchStrategy:
    return st.one_of(
        call("step", st.tuples(fleet_controls(n))),
        call("step", st.just(()), kwargs_of(controls=fleet_controls(n), n=STEPS)),
        call("step", st.tuples(st.none(), STEPS)),
        call(
            "trim",
            st.just(()),
            kwargs_of(
                airspeed=good_or_hostile(st.floats(0.0, 150.0)),
                altitude=good_or_hostile(st.floats(-10.0, 5000.0)),
            ),
        ),
        call("reset", st.tuples(fleet_indices(n))),
        call(
            "reset",
            st.just(()),
            kwargs_of(indices=fleet_indices(n), seed=good_or_hostile(st.integers(0, 2**64 - 1))),
        ),
        fleet_set_state(n),
        call("snapshot"),
        call("restore", st.tuples(snapshot_refs())),
        call("definition"),
        call("__len__"),
        prop(
            "controls",
            "observations",
            "signal_array",
            "signals",
            "signal_columns",
            "signal_units",
            "spawn_positions",
            "n",
            "aircraft_count",
            "dt",
            "seed",
            "ccd",
            "threads",
            "time",
            "steps",
        ),
    )


class Write:
    """The caller writes ``value`` into ``fleet.controls[row, col]`` (numpy's assignment, not a pfc
    call: a NaN written there must make the next step raise, and change nothing)."""

    def __init__(self, row: int, col: int, value: float) -> None:
        self.row, self.col, self.value = row, col, value

    def __repr__(self) -> str:
        return f".controls[{self.row}, {self.col}] = {self.value!r}"


def fleet_setup(draw: Draw) -> tuple[pfc.Fleet, int]:
    n = draw(st.integers(1, 6), label="n")
    f = pfc.Fleet(
        draw(st.sampled_from(pfc.PRESETS), label="preset"),
        n=n,
        seed=draw(st.integers(0, 3), label="seed"),
        threads=draw(st.sampled_from([None, 1, 2]), label="threads"),
        wind=draw(st.one_of(st.none(), st.tuples(*[st.floats(-20.0, 20.0)] * 3)), label="wind"),
    )
    if draw(st.booleans(), label="trimmed"):
        with contextlib.suppress(pfc.TrimError):  # the glider has no engine to hold level flight
            f.trim(airspeed=50.0, altitude=500.0)
    return f, n


@FUZZ
@given(st.data())
def test_fleet_calls(data: st.DataObject) -> None:
    f, n = fleet_setup(data.draw)
    ctx = context(f)
    writes = st.builds(Write, st.integers(0, n - 1), st.integers(0, 4), FLOATS)
    for _ in range(data.draw(st.integers(1, CALLS), label="calls")):
        c = data.draw(st.one_of(fleet_calls(n), writes), label="call")
        if isinstance(c, Write):
            with np.errstate(all="ignore"):
                f.controls[c.row, c.col] = c.value
            continue
        raised, _ = checked(f, lambda: c.run(f, ctx), f"fleet{c!r}")
        if not raised and c.name == "step":
            assert (
                non_finite(f.controls, "controls") == []
            ), "a step returned with non-finite controls"


# A caller may make the controls array read-only (``fleet.controls.flags.writeable = False``);
# every call must then raise an ArgumentError naming `controls` or work, never panic.
@FEW
@given(st.data())
def test_fleet_with_read_only_controls(data: st.DataObject) -> None:
    f, n = fleet_setup(data.draw)
    ctx = context(f)
    if data.draw(st.booleans(), label="out-of-range throttle (step must clamp it)"):
        f.controls[:, 3] = 2.0
    f.controls.flags.writeable = False
    for _ in range(data.draw(st.integers(1, 3), label="calls")):
        c = data.draw(fleet_calls(n), label="call")
        checked(f, lambda: c.run(f, ctx), f"fleet{c!r} with read-only controls")


@FUZZ
@given(
    aircraft=AIRCRAFT,
    n=st.one_of(
        st.integers(1, 6), st.integers(max_value=0), st.integers(min_value=2**20 + 1), WEIRD, FLOATS
    ),
    kwargs=kwargs_of(
        dt=st.one_of(st.sampled_from([1 / 120, 0.1, 1e-40]), SCALARS),
        seed=good_or_hostile(st.integers(0, 2**64 - 1)),
        threads=st.one_of(
            st.none(),
            st.integers(1, 2),
            st.integers(max_value=0),
            st.integers(min_value=257),
            WEIRD,
            FLOATS,
        ),
        wind=st.one_of(st.none(), vectors(3, 50.0), st.just(lambda p, t: (0.0, 0.0, 0.0))),
        ccd=good_or_hostile(st.booleans()),
    ),
)
def test_fleet_constructor(aircraft: object, n: object, kwargs: dict[str, Any]) -> None:
    raised, f = checked(None, lambda: pfc.Fleet(aircraft, n, **kwargs), "pfc.Fleet(...)")
    if not raised:
        checked(f, lambda: f.step(n=3), "fleet.step(n=3)")


# ---------------------------------------------------------------------------------------------
# Pilot, free functions, definitions, files, snapshots
# ---------------------------------------------------------------------------------------------

MISSION = good_or_hostile(st.floats(-1e3, 1e4))


@FEW
@given(
    kwargs=kwargs_of(
        target_altitude=MISSION,
        turn_deg=MISSION,
        turn_bank_deg=MISSION,
        climb_pitch_deg=MISSION,
        rotate_speed_kmh=MISSION,
        cruise_speed_kmh=MISSION,
    ),
    preset=st.sampled_from(pfc.PRESETS),
    trimmed=st.booleans(),
    target=st.one_of(st.just("sim"), WEIRD, st.just("fleet")),
    aircraft=INDEX,
    ticks=st.integers(1, 40),
)
def test_pilot(
    kwargs: dict, preset: str, trimmed: bool, target: object, aircraft: object, ticks: int
) -> None:
    raised, pilot = checked(None, lambda: pfc.Pilot(**kwargs), "pfc.Pilot(...)")
    if raised:
        return
    for k, v in kwargs.items():
        if v is not None:
            assert pilot.config[k] == float(
                np.float32(float(v))
            ), k  # stored as the f32 it flies with
    sim = pfc.Sim(preset)
    if trimmed:
        with contextlib.suppress(pfc.TrimError):  # the glider has no engine to hold level flight
            sim.trim(airspeed=50.0, altitude=300.0)
    arg = sim if target == "sim" else pfc.Fleet(n=1) if target == "fleet" else target
    for _ in range(ticks):
        raised, controls = checked(sim, lambda: pilot.fly(arg, aircraft), "pilot.fly(...)")
        if raised:
            return
        assert controls == sim.get_controls(aircraft)
        sim.step()
        assert outputs_problems(pilot) == [] and outputs_problems(sim) == []


ANGLES = good_or_hostile(st.floats(-720.0, 720.0))


@FUZZ
@given(
    args=st.lists(ANGLES, max_size=4),
    kwargs=kwargs_of(heading_deg=ANGLES, pitch_deg=ANGLES, bank_deg=ANGLES),
)
def test_attitude(args: list[Any], kwargs: dict[str, Any]) -> None:
    raised, q = checked(None, lambda: pfc.attitude(*args, **kwargs), "pfc.attitude(...)")
    if not raised:
        assert len(q) == 4 and abs(math.fsum(c * c for c in q) - 1.0) < 1e-6  # a unit quaternion


@FUZZ
@given(speed=good_or_hostile(st.floats(-100.0, 100.0)), from_deg=ANGLES)
def test_wind_from(speed: object, from_deg: object) -> None:
    raised, v = checked(None, lambda: pfc.wind_from(speed, from_deg), "pfc.wind_from(...)")
    if not raised:
        s = float(np.float32(float(speed)))  # type: ignore[arg-type]
        assert len(v) == 3 and v[1] == 0.0  # horizontal
        assert math.isclose(math.hypot(v[0], v[2]), abs(s), rel_tol=1e-5, abs_tol=1e-30)


@FUZZ
# Hostile angle lists pinned as examples: text numpy cannot read and a ragged list.
@example(aircraft="trainer", surface=0, alpha="", kwargs={})
@example(aircraft="trainer", surface=0, alpha=[[1.0, 2.0], [3.0]], kwargs={})
@given(
    aircraft=st.one_of(st.sampled_from(pfc.PRESETS), AIRCRAFT),
    surface=st.one_of(
        st.integers(-5, 5),
        st.sampled_from(["wing_inner", "elevator", "rudder", "aileron", "nope"]),
        SCALARS,
    ),
    alpha=st.one_of(
        st.lists(st.floats(-180.0, 180.0), max_size=6),
        st.lists(FLOATS, max_size=4),
        st.lists(SCALARS, max_size=4),
        hostile_arrays(),
        WEIRD,
    ),
    kwargs=kwargs_of(
        model=st.one_of(st.sampled_from([None, "spec", "khan_nahon", "SPEC", ""]), SCALARS),
        deflection_deg=good_or_hostile(st.floats(-90.0, 90.0)),
    ),
)
def test_surface_coefficients(
    aircraft: object, surface: object, alpha: object, kwargs: dict[str, Any]
) -> None:
    raised, out = checked(
        None,
        lambda: pfc.surface_coefficients(aircraft, surface, alpha, **kwargs),
        "pfc.surface_coefficients(...)",
    )
    if not raised:
        cl, cd, cm = out
        assert cl.dtype == cd.dtype == cm.dtype == np.float64
        assert cl.shape == cd.shape == cm.shape == (np.asarray(alpha, dtype=np.float64).size,)


@FUZZ
@given(
    d=definitions(),
    entry=st.sampled_from(
        ["Sim", "Fleet", "aircraft_definition", "surface_coefficients", "add_aircraft"]
    ),
)
def test_definition_dicts(d: dict[str, Any], entry: str) -> None:
    if entry == "add_aircraft":
        sim = pfc.Sim()
        checked(
            sim,
            lambda: sim.add_aircraft(d, position=(0.0, 500.0, 0.0), velocity=(0.0, 0.0, -50.0)),
            "sim.add_aircraft(d)",
        )
        checked(sim, lambda: sim.step(30), "sim.step(30)")
        return
    make = {
        "Sim": lambda: pfc.Sim(d),
        "Fleet": lambda: pfc.Fleet(d, n=2),
        "aircraft_definition": lambda: pfc.aircraft_definition(d),
        "surface_coefficients": lambda: pfc.surface_coefficients(
            d, 0, [-180.0, -10.0, 0.0, 15.0, 90.0]
        ),
    }[entry]
    raised, obj = checked(None, make, f"pfc.{entry}(d)")
    if raised:
        return
    if entry == "aircraft_definition":
        assert pfc.aircraft_definition(obj) == obj  # the full definition reads back as itself
    elif entry in ("Sim", "Fleet"):
        checked(obj, lambda: obj.trim(airspeed=50.0, altitude=500.0), "trim")
        checked(obj, lambda: obj.step(n=60), "step(n=60)")


PRESET_TOML = {
    name: (REPO / "crates/pfc-rapier/presets" / f"{name}.toml").read_text() for name in pfc.PRESETS
}
TOML_TOKENS = st.sampled_from(
    [
        "nan",
        "inf",
        "-inf",
        "1e999",
        "-0.0",
        "0x7fffffffffffffff",
        "99999999999999999999",
        "1e-45",
        "3.5e38",
        '"x"',
        "[",
        "]",
        "{",
        "=",
        "[[surfaces]]",
        "[engine]",
        "true",
        "''",
        "\x00",
        "\n",
        "#",
    ]
)
TOML_DIR = tempfile.TemporaryDirectory(prefix="pfc-fuzz-")


@FEW
@given(
    preset=st.sampled_from(pfc.PRESETS),
    edits=st.lists(
        st.tuples(
            st.floats(0.0, 1.0), st.integers(0, 12), st.one_of(TOML_TOKENS, st.text(max_size=6))
        ),
        max_size=4,
    ),
    entry=st.sampled_from(["Sim", "aircraft_definition", "Path"]),
)
def test_toml_files(preset: str, edits: list[tuple[float, int, str]], entry: str) -> None:
    text = PRESET_TOML[preset]
    for where, cut, token in edits:  # replace `cut` characters at a fraction `where` of the text
        i = int(where * len(text))
        text = text[:i] + token + text[i + cut :]
    path = Path(TOML_DIR.name) / "aircraft.toml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    make = {
        "Sim": lambda: pfc.Sim(str(path)),
        "aircraft_definition": lambda: pfc.aircraft_definition(str(path)),
        "Path": lambda: pfc.Sim(path),
    }[entry]
    raised, obj = checked(None, make, f"{entry}({path.name})")
    if not raised and isinstance(obj, pfc.Sim):
        checked(obj, lambda: obj.step(n=10), "step(n=10)")


def test_snapshots_cannot_be_made_but_copy_and_pickle_through_bytes() -> None:
    sim = pfc.Sim()
    snap = sim.snapshot()
    raised, _ = checked(sim, lambda: pfc.Snapshot(), "Snapshot()")
    assert raised
    for make in (
        lambda: pickle.loads(pickle.dumps(snap)),
        lambda: copy.deepcopy(snap),
        lambda: copy.copy(snap),
    ):
        raised, other = checked(sim, make, "snapshot copy")
        assert not raised and other.to_bytes() == snap.to_bytes()
    assert snap.steps == 0 and snap.time == 0.0


def test_presets_are_fresh_lists() -> None:
    p = pfc.presets()
    p.append("cessna")
    assert pfc.presets() == list(pfc.PRESETS) == ["trainer", "glider", "twin"]


# ---------------------------------------------------------------------------------------------
# Re-entrancy and threads
# ---------------------------------------------------------------------------------------------

REENTRANT = st.sampled_from(
    [
        Call("step"),
        Call("step", (10,)),
        Call("state", None),
        Call("signals", None),
        Call("time", None),
        Call("set_controls", (), {"throttle": 0.5}),
        Call("set_state", (), {"position": (0.0, 800.0, 0.0)}),
        Call("trim"),
        Call("reset"),
        Call("snapshot"),
        Call("get_surfaces"),
        Call("add_aircraft"),
        Call("debug_lines"),
    ]
)


# A wind callable runs inside `step`. Whatever it calls on the same Sim must raise an allowed
# error or work; an exception it lets through propagates out of `step` (documented), so the
# property on the outer call is only "allowed, and finite afterwards".
@FEW
@given(inner=REENTRANT, steps=st.integers(1, 12), catch=st.booleans())
def test_sim_called_from_its_own_wind_callable(inner: Call, steps: int, catch: bool) -> None:
    errors: list[BaseException] = []
    sim: pfc.Sim

    def wind(position: np.ndarray, time: float) -> tuple[float, float, float]:
        try:
            inner.run(sim, {})
        except BaseException as e:  # noqa: BLE001
            errors.append(e)
            if not catch:
                raise
        return (1.0, 0.0, 0.0)

    sim = pfc.Sim(wind=wind)
    sim.trim(airspeed=50.0, altitude=500.0)
    try:
        sim.step(steps)
    except BaseException as e:  # noqa: BLE001
        assert is_allowed(
            e
        ), f"step, its wind callable calling sim{inner!r}, raised {type(e).__name__}: {e}"
    for e in errors:
        assert is_allowed(
            e
        ), f"sim{inner!r} inside the wind callable raised {type(e).__name__}: {e}"
    assert outputs_problems(sim) == []


#: Calls made on a Fleet while another thread steps it, per method.
THREAD_CALLS = 50
THREAD_METHODS = [
    Call("time", None),
    Call("observations", None),
    Call("steps", None),
    Call("snapshot"),
    Call("reset"),
    Call("trim"),
    Call("step"),
    Call("definition"),
]


@pytest.mark.parametrize("other", THREAD_METHODS, ids=repr)
def test_fleet_used_by_two_threads(other: Call) -> None:
    """One thread steps a Fleet over and over (the interpreter released while it steps) while this
    one makes THREAD_CALLS calls on it."""
    f = pfc.Fleet(n=64, threads=1)
    f.trim(airspeed=50.0, altitude=800.0)
    started, stop, errors = threading.Event(), threading.Event(), []

    def stepper() -> None:
        started.set()
        try:
            while not stop.is_set():
                f.step(n=60)
                time.sleep(0.001)  # a gap in which a call that waits for the Fleet gets it
        except BaseException as e:  # noqa: BLE001
            errors.append(e)

    t = threading.Thread(target=stepper)
    t.start()
    assert started.wait(10.0)
    for _ in range(THREAD_CALLS):
        try:
            other.run(f, {})
        except BaseException as e:  # noqa: BLE001
            errors.append(e)
    stop.set()
    t.join()
    bad = [f"{type(e).__name__}: {e}" for e in errors if not is_allowed(e)]
    assert not bad, f"fleet{other!r} while another thread steps: {sorted(set(bad))}"
    assert outputs_problems(f) == []


def test_sim_used_by_two_threads() -> None:
    """A Sim whose wind callable blocks inside `step`; another thread reads and drives it."""
    inside, proceed = threading.Event(), threading.Event()

    def wind(position: np.ndarray, time: float) -> tuple[float, float, float]:
        inside.set()
        proceed.wait(10.0)
        return (0.0, 0.0, 0.0)

    sim = pfc.Sim(wind=wind)
    errors: list[BaseException] = []
    t = threading.Thread(target=lambda: sim.step(1))
    t.start()
    assert inside.wait(10.0)
    # Released from another thread: if the calls below wait for the step, they wait 0.5 s.
    threading.Timer(0.5, proceed.set).start()
    for c in (
        Call("time", None),
        Call("state", None),
        Call("set_controls", (), {"throttle": 1.0}),
        Call("snapshot"),
    ):
        try:
            c.run(sim, {})
        except BaseException as e:  # noqa: BLE001
            errors.append(e)
    proceed.set()
    t.join()
    bad = [f"{type(e).__name__}: {e}" for e in errors if not is_allowed(e)]
    assert not bad, f"calls on a Sim another thread is stepping: {bad}"
    assert outputs_problems(sim) == []


# ---------------------------------------------------------------------------------------------
# Inputs that may kill the interpreter, and Ctrl-C: child processes
# ---------------------------------------------------------------------------------------------

#: Address-space cap of a child, bytes: the interpreter, numpy and a Fleet of 64 peak at about
#: 280 MB of address space, and the cap
#: keeps an input that allocates without end (an endless file, a 10**12-element list) from
#: taking the shared machine's memory with it.
CHILD_MEMORY = 1 << 30
#: Nesting depth of the deep containers: far past Python's recursion limit and any Rust stack.
DEPTH = 100_000
#: A claimed length no allocation can serve.
HUGE = 10**12
#: A child is killed after this long (s), a guard against a hang: no case needs more than a
#: second or two.
CHILD_TIMEOUT = 30.0
#: When the Ctrl-C cases send SIGINT, s after the long call starts.
INTERRUPT_AFTER = 0.5
#: A Ctrl-C child is killed after this long (s): a call that checks for signals stops within
#: milliseconds of the SIGINT at INTERRUPT_AFTER, so one still running at 5 s ignored it.
INTERRUPT_TIMEOUT = 5.0
#: Children run at once: one per core of the development machine, beside the in-process tests.
CHILD_WORKERS = 2

CHILD_PRELUDE = f"""
import math, os, resource, signal, struct, sys, threading, types
resource.setrlimit(resource.RLIMIT_AS, ({CHILD_MEMORY}, {CHILD_MEMORY}))
import numpy as np
import pfc
class Boom(Exception):
    pass
ALLOWED = (pfc.PfcError, TypeError, OverflowError)
DEPTH, HUGE = {DEPTH}, {HUGE}
def nest_list(x, depth=DEPTH):
    for _ in range(depth):
        x = [x]
    return x
def nest_dict(depth=DEPTH):
    x = {{}}
    for _ in range(depth):
        x = {{"a": x}}
    return x
def nest_mapping(depth=DEPTH):
    x = types.MappingProxyType({{}})
    for _ in range(depth):
        x = types.MappingProxyType({{"a": x}})
    return x
class HugeLen:
    def __len__(self):
        return 2**62
    def __getitem__(self, i):
        if i < 3:
            return 1
        raise IndexError(i)
def self_list():
    x = []
    x.append(x)
    return x
def self_dict():
    d = pfc.aircraft_definition("trainer")
    d["engine"]["again"] = d
    return d
"""
CHILD_HELPERS = "\n".join(
    inspect.getsource(f) for f in (fingerprint, capture, non_finite, outputs_problems, is_allowed)
)
CHILD_RUN = '''
def run(obj, call, interrupt=False):
    """Make call() in this child and print the verdict on the property."""
    before = capture(obj)
    if interrupt:
        threading.Timer(INTERRUPT_AFTER, os.kill, (os.getpid(), signal.SIGINT)).start()
    try:
        result = call()
    except KeyboardInterrupt:
        if not interrupt:
            raise
        problems = outputs_problems(obj)
        print("FAIL non-finite after Ctrl-C: %s" % problems if problems else "PASS interrupted")
        return
    except BaseException as e:
        if not is_allowed(e):
            print("FAIL raised %s.%s: %s" % (type(e).__module__, type(e).__qualname__, str(e)[:300]))
        elif capture(obj) != before:
            print("FAIL raised %s but changed the state" % type(e).__name__)
        else:
            print("PASS raised %s: %s" % (type(e).__name__, str(e)[:200]))
        return
    if interrupt:
        print("FAIL returned; the call was to run until Ctrl-C")
        return
    problems = outputs_problems(obj) + non_finite(result, "result")
    print("FAIL non-finite: %s" % problems[:5] if problems else "PASS returned")
'''

#: The containers that break a recursive or trusting converter, as expressions in the child.
HOSTILE_VALUES = {
    "self_list": "self_list()",
    "deep_list": "nest_list(1.0)",
    "deep_dict": "nest_dict()",
    "range_1e12": "range(HUGE)",
    "claims_2_62_items": "HugeLen()",
    "broadcast_1e12": "np.broadcast_to(1.0, (HUGE,))",
}
#: Where a definition can hide them (the mutation, applied to d = the trainer's definition).
HOSTILE_DEFINITIONS = {
    "contains_itself": "d = self_dict()",
    "self_list_surfaces": "d['surfaces'].append(d['surfaces'])",
    "deep_list_mass": "d['mass'] = nest_list(1.0)",
    "deep_dict_engine": "d['engine'] = nest_dict()",
    "deep_mapping_engine": "d['engine'] = nest_mapping()",
    "broadcast_1e12_inertia": "d['inertia'] = np.broadcast_to(1.0, (10**6, 10**6))",
}
DEFINITION_ENTRIES = {
    "Sim": "run(None, lambda: pfc.Sim(d))",
    "Fleet": "run(None, lambda: pfc.Fleet(d, n=2))",
    "aircraft_definition": "run(None, lambda: pfc.aircraft_definition(d))",
    "surface_coefficients": "run(None, lambda: pfc.surface_coefficients(d, 0, [0.0]))",
    "add_aircraft": "sim = pfc.Sim(); run(sim, lambda: sim.add_aircraft(d))",
}
VALUE_ENTRIES = {
    "Sim.set_state(position=)": "sim = pfc.Sim(); run(sim, lambda: sim.set_state(position=v))",
    "Sim.add_aircraft(velocity=)": "sim = pfc.Sim(); run(sim, lambda: sim.add_aircraft(velocity=v))",
    "Sim.set_health(failed_engines=)": "sim = pfc.Sim('twin'); run(sim, lambda: sim.set_health(failed_engines=v))",
    "Sim(wind=)": "run(None, lambda: pfc.Sim(wind=v))",
    "Fleet(wind=)": "run(None, lambda: pfc.Fleet(n=2, wind=v))",
    "Fleet.reset(indices=)": "f = pfc.Fleet(n=2); run(f, lambda: f.reset(v))",
    "Fleet.set_state(position=)": "f = pfc.Fleet(n=2); run(f, lambda: f.set_state(position=v))",
    "Fleet.set_state(indices=)": "f = pfc.Fleet(n=2); run(f, lambda: f.set_state(position=[[0, 500, 0]], indices=v))",
    "Fleet.step(controls=)": "f = pfc.Fleet(n=2); run(f, lambda: f.step(v))",
    "surface_coefficients(alpha_deg=)": "run(None, lambda: pfc.surface_coefficients('trainer', 0, v))",
    "Pilot.fly(aircraft=)": "sim = pfc.Sim(); p = pfc.Pilot(); run(sim, lambda: p.fly(sim, v))",
}
CHILD_CASES: dict[str, str] = {
    **{
        f"definition_{name}-{entry}": f"d = pfc.aircraft_definition('trainer')\n{mutation}\n{call_}"
        for name, mutation in HOSTILE_DEFINITIONS.items()
        for entry, call_ in DEFINITION_ENTRIES.items()
    },
    **{
        f"{name}-{entry}": f"v = {value}\n{call_}"
        for name, value in HOSTILE_VALUES.items()
        for entry, call_ in VALUE_ENTRIES.items()
    },
    "endless_file-Sim": "run(None, lambda: pfc.Sim('/dev/zero'))",
    "endless_file-aircraft_definition": "run(None, lambda: pfc.aircraft_definition('/dev/zero'))",
    "directory-Sim": "run(None, lambda: pfc.Sim('/'))",
    "long_name-Sim": "run(None, lambda: pfc.Sim('x' * 10**6))",
}
#: Calls that run for hours unless Ctrl-C stops them.
INTERRUPT_CASES: dict[str, str] = {
    "Sim.step(2**40)": "sim = pfc.Sim(); sim.trim(); run(sim, lambda: sim.step(2**40), interrupt=True)",
    "Sim.run(1e9)": "sim = pfc.Sim(); sim.trim(); run(sim, lambda: sim.run(1e9), interrupt=True)",
    "Sim.step(2**40) with a wind callable": (
        "sim = pfc.Sim(wind=lambda p, t: (1.0, 0.0, 0.0)); sim.trim()\n"
        "run(sim, lambda: sim.step(2**40), interrupt=True)"
    ),
    "Fleet.step(n=2**40)": "f = pfc.Fleet(n=64, threads=1); f.trim(); run(f, lambda: f.step(n=2**40), interrupt=True)",
}


def child_source(body: str) -> str:
    return "\n".join(
        [
            CHILD_PRELUDE,
            CHILD_HELPERS,
            f"INTERRUPT_AFTER = {INTERRUPT_AFTER}",
            CHILD_RUN,
            textwrap.dedent(body),
        ]
    )


def run_child(body: str, timeout: float) -> str:
    """Run a case in a fresh interpreter; a description of how it ended."""
    env = dict(os.environ, RUST_BACKTRACE="0", PYTHONFAULTHANDLER="0")
    try:
        p = subprocess.run(
            [sys.executable, "-c", child_source(body)],
            capture_output=True,
            text=True,
            timeout=timeout,
            env=env,
            check=False,
        )
    except subprocess.TimeoutExpired as e:
        out = (
            (e.stdout or b"").decode(errors="replace")
            if isinstance(e.stdout, bytes)
            else (e.stdout or "")
        )
        return f"FAIL hung: still running after {timeout} s ({out.strip()[-200:]!r})"
    if p.returncode < 0:
        tail = p.stderr.strip().splitlines()[:3]
        return f"FAIL crashed: killed by {signal.Signals(-p.returncode).name}: {tail}"
    verdicts = [line for line in p.stdout.splitlines() if line.startswith(("PASS", "FAIL"))]
    if p.returncode != 0 or len(verdicts) != 1:
        return f"FAIL exit code {p.returncode}: {p.stderr.strip()[-600:]}"
    return verdicts[0]


_CHILDREN: dict[str, concurrent.futures.Future[str]] = {}


@pytest.fixture(scope="module", autouse=True)
def _children(request: pytest.FixtureRequest) -> Iterator[None]:
    """Start the child-process cases selected in this run, before the module's first test, so
    that they run (two at a time) while the in-process properties do."""
    selected = [
        item.callspec.params["case"]
        for item in request.session.items
        if getattr(item, "module", None) is sys.modules[__name__]
        and hasattr(item, "callspec")
        and "case" in item.callspec.params
    ]
    pool = concurrent.futures.ThreadPoolExecutor(CHILD_WORKERS)
    # The Ctrl-C cases first: they are the slowest when they fail.
    for case in sorted(selected, key=lambda c: c not in INTERRUPT_CASES):
        if case in INTERRUPT_CASES:
            _CHILDREN[case] = pool.submit(run_child, INTERRUPT_CASES[case], INTERRUPT_TIMEOUT)
        else:
            _CHILDREN[case] = pool.submit(run_child, CHILD_CASES[case], CHILD_TIMEOUT)
    yield
    pool.shutdown(cancel_futures=True)


@pytest.mark.parametrize("case", list(CHILD_CASES))
def test_hostile_input_in_a_child_process(case: str) -> None:
    verdict = _CHILDREN[case].result()
    assert verdict.startswith("PASS"), f"{case}: {verdict}"


@pytest.mark.parametrize("case", list(INTERRUPT_CASES))
def test_ctrl_c_stops_a_long_call(case: str) -> None:
    verdict = _CHILDREN[case].result()
    assert verdict == "PASS interrupted", f"{case}: {verdict}"
