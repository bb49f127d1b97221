//! `pfc.Snapshot`: the exact state of a `Sim` or a `Fleet`, for RL resets, branching and
//! checkpoints.
//!
//! A snapshot holds pfc-rapier's [`WorldSnapshot`] of every world (rapier's sets, contact
//! manifolds and warm-start impulses, every flight model, time and step count), so a restored run
//! continues bit-identically, plus what its owner keeps outside the worlds: the seed (for later
//! `reset`s) and, for a Fleet, the controls in force. A Python wind callable is not part of it: a
//! stateful one must be restored by its owner.
//!
//! # Where a snapshot can be restored
//!
//! A snapshot records its [`Owner`]: the kind (Sim or Fleet), the aircraft count, `dt`, `ccd`, a
//! fingerprint of the aircraft definitions, a Fleet's constant wind and its place in a sharded
//! fleet (`first_index`, `fleet_size`). `restore` refuses a snapshot whose owner differs from
//! the simulation's in any of these, naming the first field that differs.
//!
//! A snapshot taken in this process can only be restored into the object it came from (two
//! Fleets alike in every field above are still two simulations; restoring one's state into the
//! other is almost always a mistake). A snapshot read back with `Snapshot.from_bytes` (a file, a
//! pickle, another process) has no such object: it restores into any simulation with the same
//! owner fields. The bytes format is in [`crate::snapshot_bytes`].

use pfc_core::aircraft::AircraftDef;
use pfc_rapier::WorldSnapshot;
use pfc_rapier::snapshot::fnv1a64;
use pyo3::prelude::*;
use pyo3::pybacked::PyBackedBytes;
use pyo3::types::{PyBytes, PyType};

use crate::error::{Error, Result, guard};
use crate::snapshot_bytes::{self, Saved};
pub(crate) use crate::snapshot_bytes::{Kind, Owner};

/// A 64-bit fingerprint of aircraft definitions: FNV-1a over their postcard encoding (every float
/// as its bits), so any change to any field of any definition changes it (barring a 2⁻⁶⁴
/// collision).
pub(crate) fn fingerprint<'a>(defs: impl IntoIterator<Item = &'a AircraftDef>) -> u64 {
    let mut bytes = Vec::new();
    for d in defs {
        bytes = postcard::to_extend(d, bytes)
            .expect("an aircraft definition serializes (pfc-rapier saves it the same way)");
    }
    fnv1a64(&bytes)
}

/// The exact state of a simulation at one instant.
#[pyclass(module = "pfc._pfc", frozen)]
pub(crate) struct Snapshot {
    saved: Saved,
    /// The uid of the simulation that took it; `None` when read from bytes.
    origin: Option<u64>,
}

impl Snapshot {
    /// A snapshot of `worlds`, taken by the simulation `uid`.
    pub(crate) fn new(
        worlds: Vec<WorldSnapshot>,
        uid: u64,
        owner: Owner,
        seed: u64,
        extra: Vec<f32>,
    ) -> Self {
        let saved = Saved {
            worlds,
            owner,
            seed,
            extra,
        };
        Self {
            saved,
            origin: Some(uid),
        }
    }

    /// The first world.
    pub(crate) fn world(&self) -> &WorldSnapshot {
        &self.saved.worlds[0]
    }

    /// Every world.
    pub(crate) fn worlds(&self) -> &[WorldSnapshot] {
        &self.saved.worlds
    }

    /// The owner's extra state.
    pub(crate) fn extra(&self) -> &[f32] {
        &self.saved.extra
    }

    /// The owner's seed.
    pub(crate) fn seed(&self) -> u64 {
        self.saved.seed
    }

    /// An error unless this snapshot can be restored into the simulation `uid` described by
    /// `current` (see the module docs); it names the first field that differs.
    pub(crate) fn check(&self, uid: u64, current: &Owner) -> Result<()> {
        let (was, now) = (&self.saved.owner, current);
        let kind = now.kind.name();
        let refuse = |reason: String| Err(Error::Snapshot { reason });
        if was.kind != now.kind {
            return refuse(format!(
                "this snapshot was taken of a {}, it cannot be restored into a {kind}",
                was.kind.name()
            ));
        }
        if self.origin.is_some_and(|o| o != uid) {
            return refuse(format!(
                "this snapshot was taken of another simulation; a {kind} can only restore its \
                 own snapshots (or one read back with Snapshot.from_bytes(snapshot.to_bytes()))"
            ));
        }
        if was.aircraft != now.aircraft {
            return refuse(format!(
                "this snapshot has {} aircraft, the {kind} now has {}",
                was.aircraft, now.aircraft
            ));
        }
        if was.fingerprint != now.fingerprint {
            return refuse(format!(
                "this snapshot's aircraft definitions differ from this {kind}'s (fingerprint \
                 {:#018x}, this {kind} {:#018x})",
                was.fingerprint, now.fingerprint
            ));
        }
        for (name, read) in ENVELOPE {
            let (was, now) = (read(was), read(now));
            if !was.same(&now) {
                return refuse(format!(
                    "this snapshot was taken with {name} = {was}, this {kind} has {name} = {now}"
                ));
            }
        }
        Ok(())
    }
}

/// How `Snapshot::check` reads one envelope field from an owner.
type ReadField = fn(&Owner) -> Value;

/// The envelope `Snapshot::check` compares after the kind, origin, aircraft count and definitions,
/// in this order: one row a field, its name as the Python argument spells it. A new envelope field
/// is one row here.
const ENVELOPE: [(&str, ReadField); 5] = [
    ("dt", |o| Value::Seconds(o.dt)),
    ("ccd", |o| Value::Bool(o.ccd)),
    ("wind", |o| Value::MetresPerSecond(o.wind)),
    ("first_index", |o| Value::Count(o.first_index)),
    ("fleet_size", |o| Value::MaybeCount(o.fleet_size)),
];

/// An envelope field's value, as `Snapshot::check` compares it (floats bit for bit: a restored
/// run is bit-identical only under bit-identical settings) and shows it (with its unit, in
/// Python's spelling).
enum Value {
    Seconds(f32),
    Bool(bool),
    MetresPerSecond([f32; 3]),
    Count(usize),
    MaybeCount(Option<usize>),
}

impl Value {
    /// Whether two values of one field are the same setting.
    fn same(&self, other: &Value) -> bool {
        match (self, other) {
            (Value::Seconds(a), Value::Seconds(b)) => a.to_bits() == b.to_bits(),
            (Value::Bool(a), Value::Bool(b)) => a == b,
            (Value::MetresPerSecond(a), Value::MetresPerSecond(b)) => {
                a.map(f32::to_bits) == b.map(f32::to_bits)
            }
            (Value::Count(a), Value::Count(b)) => a == b,
            (Value::MaybeCount(a), Value::MaybeCount(b)) => a == b,
            _ => false,
        }
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Seconds(s) => write!(f, "{s} s"),
            Value::Bool(b) => f.write_str(if *b { "True" } else { "False" }),
            Value::MetresPerSecond(v) => write!(f, "{v:?} m/s"),
            Value::Count(n) => write!(f, "{n}"),
            Value::MaybeCount(None) => f.write_str("None"),
            Value::MaybeCount(Some(n)) => write!(f, "{n}"),
        }
    }
}

#[pymethods]
impl Snapshot {
    /// Simulation time of the snapshot, s.
    #[getter]
    fn time(&self) -> f64 {
        self.saved.worlds.first().map_or(0.0, |w| w.time())
    }

    /// Fixed steps taken when the snapshot was made.
    #[getter]
    fn steps(&self) -> u64 {
        self.saved.worlds.first().map_or(0, |w| w.steps())
    }

    /// What it was taken of: "Sim" or "Fleet".
    #[getter]
    fn kind(&self) -> &'static str {
        self.saved.owner.kind.name()
    }

    /// Number of aircraft.
    #[getter]
    fn aircraft_count(&self) -> usize {
        self.saved.owner.aircraft
    }

    /// The snapshot as bytes (versioned, checksummed; see docs/python.md): write them to a file,
    /// send them to another process, read them back with `Snapshot.from_bytes`.
    fn to_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = guard(|| Ok(snapshot_bytes::encode(&self.saved)))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// A snapshot from what `to_bytes` wrote (`bytes` or `bytearray`). Raises `SnapshotError`
    /// naming what is wrong: not a snapshot, another format version, truncated or oversized,
    /// flipped bits (checksum).
    #[classmethod]
    fn from_bytes(_cls: &Bound<'_, PyType>, data: &Bound<'_, PyAny>) -> PyResult<Snapshot> {
        let bytes: PyBackedBytes = data.extract().map_err(|_| {
            Error::argument(
                "data",
                format!(
                    "expected bytes or bytearray (what Snapshot.to_bytes returns), got {}",
                    data.get_type()
                        .name()
                        .map_or("an unknown type".to_string(), |n| n.to_string())
                ),
            )
        })?;
        let saved = guard(|| snapshot_bytes::decode(&bytes))?;
        Ok(Snapshot {
            saved,
            origin: None,
        })
    }

    /// Pickle through the bytes: `(Snapshot.from_bytes, (snapshot.to_bytes(),))`.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let from_bytes = slf.get_type().getattr("from_bytes")?;
        Ok((from_bytes, (slf.get().to_bytes(slf.py())?,)))
    }

    fn __repr__(&self) -> String {
        format!(
            "Snapshot(kind='{}', time={:.3}, steps={}, aircraft={})",
            self.kind(),
            self.time(),
            self.steps(),
            self.saved.owner.aircraft
        )
    }
}
