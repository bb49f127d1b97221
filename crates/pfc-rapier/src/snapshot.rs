//! [`WorldSnapshot`]: the exact state of a [`World`], to restore and replay bit-identically, in
//! memory or (with the `serde` feature) as bytes.
//!
//! # What is saved
//!
//! A snapshot holds clones of rapier's body, collider and joint sets, the island manager, the broad
//! phase, the narrow phase (contact manifolds and their warm-start impulses), the CCD solver and the
//! integration parameters, plus every aircraft's flight model (engines, wind and gust clocks,
//! smoothed signals, inputs, last output, last good pose, the last wheel states and the contact
//! report with its latched touchdown and crash) and its own steady wind
//! ([`World::set_aircraft_wind`]), the time, the step count and the [`World::advance`]
//! accumulator.
//!
//! Not included: the weather source (a [`pfc_core::wind::WeatherSource`] may hold state the world
//! cannot clone; a stateless one such as [`pfc_core::wind::ConstantWind`] needs nothing: set the
//! same one on the world you restore into) and rapier's `PhysicsPipeline`, which only holds
//! per-step workspace (restore gives the world a fresh one). The [`crate::WorldConfig`] is not
//! saved either: restore into a world built with the same configuration.
//!
//! # Bytes (feature `serde`)
//!
//! With the `serde` feature (these items are documented only when it is on), [`WorldSnapshot`] is
//! `Serialize + Deserialize` and
//! `WorldSnapshot::to_bytes` / `WorldSnapshot::from_bytes` write and read this versioned,
//! checksummed format (integers little-endian):
//!
//! | offset | size, bytes | field |
//! |---|---|---|
//! | 0 | 8 | `MAGIC`, `b"PFCSNAP\0"` |
//! | 8 | 4 | format version, `u32` (`FORMAT_VERSION`) |
//! | 12 | 8 | payload length `n`, `u64` |
//! | 20 | `n` | payload: the snapshot in [postcard](https://docs.rs/postcard) (serde, floats as their raw IEEE bits) |
//! | 20 + `n` | 8 | checksum, `u64`: 64-bit FNV-1a over bytes `0 .. 20 + n` (header and payload) |
//!
//! `WorldSnapshot::from_bytes` refuses, each with its own `SnapshotError` variant: another
//! magic, another format version (expected and found), a buffer whose length is not the one the
//! header announces (a truncated buffer; expected and found), a checksum mismatch (flipped bits:
//! FNV-1a XORs each byte in and multiplies by an odd prime, a bijection, so any change confined to
//! one byte always changes the checksum), a payload that does not decode, and an aircraft
//! definition that no longer validates.
//!
//! **Version rule:** any change to a saved type (a field added, removed, reordered or retyped in
//! this crate, in pfc-core's state, or a rapier upgrade that changes its serde layout) bumps
//! `FORMAT_VERSION`. The payload is not self-describing: old bytes are refused, not guessed at.
//!
//! **Aircraft definitions.** Each aircraft is saved as its [`pfc_core::aircraft::AircraftDef`] and
//! validated again on load ([`pfc_core::aircraft::AircraftDef::validate`]), so the loaded
//! [`pfc_core::aircraft::Aircraft`] is the one the definition gives today; a definition that no
//! longer validates fails with `SnapshotError::Definition`. Validating a definition builds its
//! tables (about 8 ms for the trainer), so each thread remembers the last
//! `shared_aircraft::MEMO_LEN` definitions it validated, keyed by their exact postcard bytes:
//! aircraft with the same definition get one shared `Arc<Aircraft>`, validated once (a world of
//! 64 trainers loads in one validation, not 64), and the same value as a fresh validation.
//!
//! **Floats.** postcard writes every `f32`/`f64` as its bits, so a round trip is bit-exact, NaN
//! payloads included (the inputs are the only place a NaN can sit: the caller's controls are
//! stored as given and cleaned by the tick; everything the tick writes is sanitized).
//!
//! **Bit-identity.** A world restored from `from_bytes(&snap.to_bytes())` steps exactly as one
//! restored from `snap`, and `to_bytes` of the loaded snapshot gives the same bytes
//! (tests/rapier_snapshot_bytes.rs, through ground contact and in trimmed flight).
//!
//! ```
//! # #[cfg(feature = "serde")]
//! # {
//! use pfc_rapier::{World, WorldSnapshot, presets};
//! use pfc_core::math::Vec3;
//! let mut w = World::default();
//! w.spawn_trimmed(presets::trainer(), Vec3::new(0.0, 500.0, 0.0), 0.0, 50.0)?;
//! w.step();
//! let bytes = w.snapshot().to_bytes();
//! let digest = {
//!     w.step();
//!     w.digest()
//! };
//! let loaded = WorldSnapshot::from_bytes(&bytes).expect("the bytes we just wrote");
//! assert_eq!(loaded.steps(), 1);
//! w.restore(&loaded);
//! w.step();
//! assert_eq!(w.digest(), digest);
//! # }
//! # Ok::<(), pfc_rapier::Error>(())
//! ```

#[cfg(feature = "serde")]
use pfc_core::aircraft::DefinitionError;
use rapier3d::prelude::*;

use crate::world::{Slot, World};

/// The exact state of a [`World`] at one instant (see the [module](self) docs).
#[derive(Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WorldSnapshot {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd_solver: CCDSolver,
    integration_parameters: IntegrationParameters,
    slots: Vec<Option<Slot>>,
    time: f64,
    steps: u64,
    accumulator: f32,
    synced_colliders: usize,
}

impl World {
    /// Capture the exact state: rapier's sets, islands, broad and narrow phase, CCD, every flight
    /// model, the time and the step count. The weather source is not included: a stateful source
    /// must be restored by its owner.
    pub fn snapshot(&self) -> WorldSnapshot {
        // Every field is named, so that a new one does not compile until it is saved or said not
        // to be.
        let World {
            bodies,
            colliders,
            islands,
            broad_phase,
            narrow_phase,
            impulse_joints,
            multibody_joints,
            soft_bodies,
            ccd_solver,
            integration_parameters,
            // Per-step workspace only: restore gives the world a fresh one.
            pipeline: _,
            // Fixed when the world is built: a snapshot restores into the world it came from.
            config: _,
            // Not clonable in general: a stateful source is restored by its owner.
            weather: _,
            slots,
            time,
            steps,
            accumulator,
            // Fixed when the world is built (the default ground's handle).
            ground: _,
            // Scratch buffers, refilled every step.
            scene_buffer: _,
            scene_aabbs: _,
            free_moves: _,
            // A diagnostic count, not part of the state.
            free_substeps: _,
            synced_colliders,
        } = self;
        WorldSnapshot {
            bodies: bodies.clone(),
            colliders: colliders.clone(),
            islands: islands.clone(),
            broad_phase: broad_phase.clone(),
            narrow_phase: narrow_phase.clone(),
            impulse_joints: impulse_joints.clone(),
            multibody_joints: multibody_joints.clone(),
            soft_bodies: soft_bodies.clone(),
            ccd_solver: ccd_solver.clone(),
            integration_parameters: *integration_parameters,
            slots: slots.clone(),
            time: *time,
            steps: *steps,
            accumulator: *accumulator,
            synced_colliders: *synced_colliders,
        }
    }

    /// Return to a [`WorldSnapshot`] of this world: the run continues bit-identically.
    pub fn restore(&mut self, snapshot: &WorldSnapshot) {
        let WorldSnapshot {
            bodies,
            colliders,
            islands,
            broad_phase,
            narrow_phase,
            impulse_joints,
            multibody_joints,
            soft_bodies,
            ccd_solver,
            integration_parameters,
            slots,
            time,
            steps,
            accumulator,
            synced_colliders,
        } = snapshot;
        // Every field is named, so that a new one does not compile until it is restored or said
        // not to be.
        let World {
            bodies: w_bodies,
            colliders: w_colliders,
            islands: w_islands,
            broad_phase: w_broad_phase,
            narrow_phase: w_narrow_phase,
            impulse_joints: w_impulse_joints,
            multibody_joints: w_multibody_joints,
            soft_bodies: w_soft_bodies,
            ccd_solver: w_ccd_solver,
            integration_parameters: w_integration_parameters,
            pipeline: w_pipeline,
            // Kept: fixed when the world is built.
            config: _,
            // Kept: a stateful source is restored by its owner.
            weather: _,
            slots: w_slots,
            time: w_time,
            steps: w_steps,
            accumulator: w_accumulator,
            // Kept: fixed when the world is built.
            ground: _,
            // Kept: scratch buffers, refilled every step.
            scene_buffer: _,
            scene_aabbs: _,
            free_moves: _,
            // A diagnostic count, not part of the state.
            free_substeps: _,
            synced_colliders: w_synced_colliders,
        } = self;
        // Whole new values, as cloned (not `clone_from`, which could keep a map's old layout).
        *w_bodies = bodies.clone();
        *w_colliders = colliders.clone();
        *w_islands = islands.clone();
        *w_broad_phase = broad_phase.clone();
        *w_narrow_phase = narrow_phase.clone();
        *w_impulse_joints = impulse_joints.clone();
        *w_multibody_joints = multibody_joints.clone();
        *w_soft_bodies = soft_bodies.clone();
        *w_ccd_solver = ccd_solver.clone();
        *w_integration_parameters = *integration_parameters;
        // Per-step workspace only: a fresh one.
        *w_pipeline = PhysicsPipeline::new();
        *w_slots = slots.clone();
        *w_time = *time;
        *w_steps = *steps;
        *w_accumulator = *accumulator;
        *w_synced_colliders = *synced_colliders;
    }
}

/// A summary (time, steps, counts): the full state is too large to print.
impl core::fmt::Debug for WorldSnapshot {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("WorldSnapshot")
            .field("time", &self.time)
            .field("steps", &self.steps)
            .field("bodies", &self.bodies.len())
            .field("colliders", &self.colliders.len())
            .field("aircraft", &self.slots.iter().flatten().count())
            .finish_non_exhaustive()
    }
}

impl WorldSnapshot {
    /// Simulation time of the snapshot, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Fixed steps taken when the snapshot was made.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Number of aircraft in the world.
    pub fn aircraft(&self) -> usize {
        self.slots.iter().flatten().count()
    }
}

/// The first 8 bytes of every snapshot file.
#[cfg(feature = "serde")]
pub const MAGIC: [u8; 8] = *b"PFCSNAP\0";

/// The format version [`WorldSnapshot::to_bytes`] writes and [`WorldSnapshot::from_bytes`]
/// accepts. Bump it on any change to a saved type (see the [module](self) docs). Version 4 saves
/// each flight body's [`crate::ImpulseMode`] (a world's aircraft fly summed by default, a loaded
/// one used to come back per point and round differently) and each aircraft's strut-ray reach
/// (the sphere about its centre of mass that holds its wheels' rays); version 3 saves each flight body's
/// contact report ([`crate::contact`]) and the contact signals; version 2 had neither, version 1
/// no toe brakes and no wheel states.
#[cfg(feature = "serde")]
pub const FORMAT_VERSION: u32 = 4;

/// Magic, version and payload length, bytes.
#[cfg(feature = "serde")]
pub const HEADER_LEN: usize = 8 + 4 + 8;

/// The trailing FNV-1a checksum, bytes.
#[cfg(feature = "serde")]
pub const CHECKSUM_LEN: usize = 8;

/// Why [`WorldSnapshot::from_bytes`] refused a buffer.
#[cfg(feature = "serde")]
#[derive(Clone, Debug, PartialEq)]
pub enum SnapshotError {
    /// The first 8 bytes are not [`MAGIC`]: not a pfc snapshot.
    Magic {
        /// The first 8 bytes found.
        found: [u8; 8],
    },
    /// Written by another format version.
    Version {
        /// [`FORMAT_VERSION`].
        expected: u32,
        /// The version in the header.
        found: u32,
    },
    /// The buffer is not as long as its header says (truncated, or with bytes after the checksum).
    Length {
        /// The length the header announces, bytes; [`HEADER_LEN`] + [`CHECKSUM_LEN`] when not even
        /// the header is there.
        expected: u64,
        /// The buffer's length, bytes.
        found: u64,
    },
    /// The checksum over header and payload does not match: flipped bits.
    Checksum {
        /// The checksum stored in the buffer.
        expected: u64,
        /// The checksum of the bytes as found.
        found: u64,
    },
    /// The checksum matches but the payload does not decode as this version's snapshot.
    Decode(String),
    /// A saved aircraft definition no longer validates.
    Definition(DefinitionError),
}

#[cfg(feature = "serde")]
impl core::fmt::Display for SnapshotError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SnapshotError::Magic { found } => {
                write!(f, "not a pfc snapshot: magic {found:?}, expected {MAGIC:?}")
            }
            SnapshotError::Version { expected, found } => write!(
                f,
                "snapshot format version {found}, expected version {expected}"
            ),
            SnapshotError::Length { expected, found } => write!(
                f,
                "truncated or oversized snapshot: expected {expected} bytes, found {found}"
            ),
            SnapshotError::Checksum { expected, found } => write!(
                f,
                "snapshot checksum mismatch (FNV-1a 64): stored {expected:#018x}, computed {found:#018x}"
            ),
            SnapshotError::Decode(msg) => write!(f, "snapshot payload does not decode: {msg}"),
            SnapshotError::Definition(e) => {
                write!(
                    f,
                    "an aircraft definition in the snapshot no longer validates: {e}"
                )
            }
        }
    }
}

#[cfg(feature = "serde")]
impl std::error::Error for SnapshotError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SnapshotError::Definition(e) => Some(e),
            _ => None,
        }
    }
}

#[cfg(feature = "serde")]
impl WorldSnapshot {
    /// The snapshot in the versioned, checksummed format of the [module](self) docs.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(HEADER_LEN);
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&0u64.to_le_bytes());
        let mut out = postcard::to_extend(self, out)
            .expect("every saved type serializes (no maps with non-string keys, no custom shapes)");
        let payload_len = (out.len() - HEADER_LEN) as u64;
        out[HEADER_LEN - 8..HEADER_LEN].copy_from_slice(&payload_len.to_le_bytes());
        let checksum = fnv1a64(&out);
        out.extend_from_slice(&checksum.to_le_bytes());
        out
    }

    /// Read what [`WorldSnapshot::to_bytes`] wrote. Refuses another magic or version, a wrong
    /// length, a checksum mismatch, an undecodable payload and an aircraft definition that no
    /// longer validates, in that order of checks (see [`SnapshotError`]).
    pub fn from_bytes(bytes: &[u8]) -> Result<WorldSnapshot, SnapshotError> {
        let found_len = bytes.len() as u64;
        let short = SnapshotError::Length {
            expected: (HEADER_LEN + CHECKSUM_LEN) as u64,
            found: found_len,
        };
        let magic: [u8; 8] = bytes.get(0..8).ok_or(short.clone())?.try_into().unwrap();
        if magic != MAGIC {
            return Err(SnapshotError::Magic { found: magic });
        }
        let version =
            u32::from_le_bytes(bytes.get(8..12).ok_or(short.clone())?.try_into().unwrap());
        if version != FORMAT_VERSION {
            return Err(SnapshotError::Version {
                expected: FORMAT_VERSION,
                found: version,
            });
        }
        let payload_len =
            u64::from_le_bytes(bytes.get(12..HEADER_LEN).ok_or(short)?.try_into().unwrap());
        let expected_len = payload_len.saturating_add((HEADER_LEN + CHECKSUM_LEN) as u64);
        if found_len != expected_len {
            return Err(SnapshotError::Length {
                expected: expected_len,
                found: found_len,
            });
        }
        let (body, stored) = bytes.split_at(bytes.len() - CHECKSUM_LEN);
        let stored = u64::from_le_bytes(stored.try_into().unwrap());
        let computed = fnv1a64(body);
        if stored != computed {
            return Err(SnapshotError::Checksum {
                expected: stored,
                found: computed,
            });
        }
        shared_aircraft::take_definition_error();
        match postcard::take_from_bytes::<WorldSnapshot>(&body[HEADER_LEN..]) {
            Ok((snapshot, [])) => Ok(snapshot),
            Ok((_, rest)) => Err(SnapshotError::Decode(format!(
                "{} bytes left after the snapshot",
                rest.len()
            ))),
            Err(e) => Err(match shared_aircraft::take_definition_error() {
                Some(d) => SnapshotError::Definition(d),
                None => SnapshotError::Decode(e.to_string()),
            }),
        }
    }
}

/// 64-bit FNV-1a (offset basis 0xcbf29ce484222325, prime 0x100000001b3): the checksum of
/// [`WorldSnapshot::to_bytes`], public so that a format wrapping these bytes can use the same one.
#[cfg(feature = "serde")]
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    bytes
        .iter()
        .fold(OFFSET_BASIS, |h, &b| (h ^ b as u64).wrapping_mul(PRIME))
}

/// Serde for a [`crate::FlightBody`]'s `Arc<Aircraft>`: saved as its definition, validated again
/// on load.
#[cfg(feature = "serde")]
pub(crate) mod shared_aircraft {
    use std::cell::RefCell;
    use std::sync::Arc;

    use pfc_core::aircraft::{Aircraft, AircraftDef, DefinitionError};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    std::thread_local! {
        /// The last definition that failed to validate on this thread. A format such as postcard
        /// keeps no message in its custom errors, so [`super::WorldSnapshot::from_bytes`] reads
        /// the structured error from here.
        static DEFINITION_ERROR: RefCell<Option<DefinitionError>> = const { RefCell::new(None) };
    }

    /// Validated definitions remembered per thread: a snapshot holds one aircraft type or a few,
    /// and 8 cover a mixed scene while bounding what a thread holds on to.
    pub(crate) const MEMO_LEN: usize = 8;

    std::thread_local! {
        /// The last [`MEMO_LEN`] definitions validated on this thread, oldest first: their
        /// postcard bytes and the aircraft they gave.
        static MEMO: RefCell<Vec<(Vec<u8>, Arc<Aircraft>)>> = const { RefCell::new(Vec::new()) };
    }

    /// Take (and clear) the last definition error of this thread.
    pub(super) fn take_definition_error() -> Option<DefinitionError> {
        DEFINITION_ERROR.with(|c| c.borrow_mut().take())
    }

    pub(crate) fn serialize<S: Serializer>(a: &Arc<Aircraft>, s: S) -> Result<S::Ok, S::Error> {
        a.def().serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Arc<Aircraft>, D::Error> {
        let def = AircraftDef::deserialize(d)?;
        // The exact bytes (floats as bits), not `==`: -0.0 == 0.0, but may not validate the same.
        let key = postcard::to_allocvec(&def).ok();
        if let Some(hit) = key.as_ref().and_then(|k| {
            MEMO.with(|m| {
                let m = m.borrow();
                m.iter().find(|(mk, _)| mk == k).map(|(_, a)| a.clone())
            })
        }) {
            return Ok(hit);
        }
        match def.validate() {
            Ok(a) => {
                let a = Arc::new(a);
                if let Some(k) = key {
                    MEMO.with(|m| {
                        let mut m = m.borrow_mut();
                        if m.len() == MEMO_LEN {
                            m.remove(0);
                        }
                        m.push((k, a.clone()));
                    });
                }
                Ok(a)
            }
            Err(e) => {
                let msg = format!("the aircraft definition no longer validates: {e}");
                DEFINITION_ERROR.with(|c| *c.borrow_mut() = Some(e));
                Err(serde::de::Error::custom(msg))
            }
        }
    }
}
