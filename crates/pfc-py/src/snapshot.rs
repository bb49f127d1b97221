//! `pfc.Snapshot`: the exact state of a `Sim` or a `Fleet`, for RL resets and branching.
//!
//! A snapshot holds pfc-rapier's [`WorldSnapshot`] of every world (rapier's sets, contact
//! manifolds and warm-start impulses, every flight model, time and step count), so a restored run
//! continues bit-identically. It can only be restored into the simulation it came from, while that
//! simulation has the same aircraft. A Python wind callable is not part of it: a stateful one must
//! be restored by its owner.

use pfc_rapier::WorldSnapshot;
use pyo3::prelude::*;

use crate::error::{Error, Result};

/// The exact state of a simulation at one instant.
#[pyclass(module = "pfc._pfc", frozen)]
pub(crate) struct Snapshot {
    worlds: Vec<WorldSnapshot>,
    uid: u64,
    aircraft: usize,
    extra: Vec<f32>,
}

impl Snapshot {
    /// A snapshot of one world, of the simulation `uid` with `aircraft` aircraft.
    pub(crate) fn new(world: WorldSnapshot, uid: u64, aircraft: usize) -> Self {
        Self::many(vec![world], uid, aircraft, Vec::new())
    }

    /// A snapshot of several worlds, with `extra` state the owner keeps outside them (a Fleet's
    /// controls).
    pub(crate) fn many(
        worlds: Vec<WorldSnapshot>,
        uid: u64,
        aircraft: usize,
        extra: Vec<f32>,
    ) -> Self {
        Self {
            worlds,
            uid,
            aircraft,
            extra,
        }
    }

    /// The first world.
    pub(crate) fn world(&self) -> &WorldSnapshot {
        &self.worlds[0]
    }

    /// Every world.
    pub(crate) fn worlds(&self) -> &[WorldSnapshot] {
        &self.worlds
    }

    /// The owner's extra state.
    pub(crate) fn extra(&self) -> &[f32] {
        &self.extra
    }

    /// An error unless this snapshot belongs to `kind` number `uid` with `aircraft` aircraft.
    pub(crate) fn check(&self, kind: &str, uid: u64, aircraft: usize) -> Result<()> {
        if self.uid != uid {
            return Err(Error::Snapshot {
                reason: format!(
                    "this snapshot was taken of another simulation; a {kind} can only restore its \
                     own snapshots"
                ),
            });
        }
        if self.aircraft != aircraft {
            return Err(Error::Snapshot {
                reason: format!(
                    "this snapshot has {} aircraft, the {kind} now has {aircraft}",
                    self.aircraft
                ),
            });
        }
        Ok(())
    }
}

#[pymethods]
impl Snapshot {
    /// Simulation time of the snapshot, s.
    #[getter]
    fn time(&self) -> f64 {
        self.worlds.first().map_or(0.0, |w| w.time())
    }

    /// Fixed steps taken when the snapshot was made.
    #[getter]
    fn steps(&self) -> u64 {
        self.worlds.first().map_or(0, |w| w.steps())
    }

    fn __repr__(&self) -> String {
        format!(
            "Snapshot(time={:.3}, steps={}, aircraft={})",
            self.time(),
            self.steps(),
            self.aircraft
        )
    }
}
