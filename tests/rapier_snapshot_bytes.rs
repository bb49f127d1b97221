//! `WorldSnapshot::to_bytes` / `from_bytes` (feature `serde`): a restore from bytes replays exactly
//! as a restore from the object, the bytes round-trip, and each kind of bad buffer is refused with
//! its own error.
//!
//! Run with `cargo test -p pfc --features serde --test rapier_snapshot_bytes`.
#![cfg(feature = "serde")]

use pfc::math::{Real, Vec3};
use pfc::prelude::*;
use pfc::rapier::snapshot::{CHECKSUM_LEN, FORMAT_VERSION, HEADER_LEN, MAGIC, SnapshotError};
use pfc::rapier::{Spawn, World, WorldSnapshot, presets};

/// Steps replayed after each restore.
const REPLAY_STEPS: usize = 600;

/// 64-bit FNV-1a, written out again here so the test checks the documented algorithm.
fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Rewrite the trailing checksum after an edit, as a forger would.
fn reseal(bytes: &mut [u8]) {
    let n = bytes.len() - CHECKSUM_LEN;
    let c = fnv1a64(&bytes[..n]);
    bytes[n..].copy_from_slice(&c.to_le_bytes());
}

fn windy() -> Box<ConstantWind> {
    Box::new(ConstantWind::from_direction(8.0, 300.0))
}

/// The digest after each of `REPLAY_STEPS` steps.
fn replay(w: &mut World) -> Vec<u64> {
    (0..REPLAY_STEPS)
        .map(|_| {
            w.step();
            w.digest()
        })
        .collect()
}

/// Restore from the object and from its bytes, replay both, and compare step by step.
fn assert_bytes_replay_like_the_object(w: &mut World) {
    let snap = w.snapshot();
    let bytes = snap.to_bytes();
    let loaded = WorldSnapshot::from_bytes(&bytes).unwrap();
    assert_eq!(loaded.to_bytes(), bytes, "re-encoding changed the bytes");
    assert_eq!(loaded.steps(), snap.steps());
    assert_eq!(loaded.time().to_bits(), snap.time().to_bits());

    w.restore(&snap);
    let from_object = replay(w);
    w.restore(&loaded);
    let from_bytes = replay(w);
    for (k, (a, b)) in from_object.iter().zip(&from_bytes).enumerate() {
        assert_eq!(a, b, "restore from bytes diverged at step {k}");
    }
}

#[test]
fn a_trimmed_trainer_replays_from_bytes_as_from_the_snapshot() {
    let mut w = World::default();
    w.set_weather(windy());
    w.spawn_trimmed(presets::trainer(), Vec3::new(0.0, 800.0, 0.0), 30.0, 50.0)
        .unwrap();
    for _ in 0..60 {
        w.step();
    }
    assert_bytes_replay_like_the_object(&mut w);
}

#[test]
fn a_trainer_on_the_runway_replays_from_bytes_through_ground_contact() {
    let trainer = presets::trainer();
    let g = pfc::rapier::world::gear_height(&trainer);
    let mut w = World::default();
    w.set_weather(windy());
    // Dropped from 0.5 m above its gear (0.32 s of fall), full throttle: bounces, settles, rolls.
    let id = w.spawn(
        trainer,
        &Spawn::on_runway(g + 0.5).controls(ControlInputs {
            throttle: 1.0,
            ..Default::default()
        }),
    );
    for _ in 0..60 {
        w.step();
    }
    let loaded = WorldSnapshot::from_bytes(&w.snapshot().to_bytes()).unwrap();
    let mut probe = World::default();
    probe.restore(&loaded);
    // The trainer stands on its [[gear]] (ray-cast struts, not rapier contacts): the wheels'
    // last contacts, which give the next strut rates, come back with the snapshot.
    assert!(
        probe.flight(id).unwrap().gear().iter().any(|x| x.contact),
        "the loaded snapshot has no active ground contact"
    );
    assert_bytes_replay_like_the_object(&mut w);
}

/// The contact report rides in the bytes (format 3): a trainer that touched down at 3 m/s and
/// broke its gear comes back with the same touchdown, the same crash and the same signals.
#[test]
fn a_crashed_trainer_comes_back_from_bytes_with_its_touchdown_and_its_crash() {
    let mut w = World::default();
    // The wheels 0.46 m above the runway, 1.3 m below the origin: 3 m/s at the touchdown.
    let pose = pfc::rapier::AircraftPose::at(Vec3::new(0.0, 1.3 + 0.4587, 0.0));
    let id = w.spawn(presets::trainer(), &Spawn::new(pose));
    for _ in 0..60 {
        w.step();
    }
    let c = w.contacts(id).unwrap().clone();
    assert!(c.touchdown.is_some() && c.crashed(), "{c:?}");
    let loaded = WorldSnapshot::from_bytes(&w.snapshot().to_bytes()).unwrap();
    let mut probe = World::default();
    probe.restore(&loaded);
    assert_eq!(probe.contacts(id).unwrap(), &c);
    assert_eq!(
        probe.signals(id).unwrap().contact_values(),
        w.signals(id).unwrap().contact_values()
    );
    assert_bytes_replay_like_the_object(&mut w);
}

#[test]
fn the_header_is_as_documented() {
    let mut w = World::default();
    w.spawn_trimmed(presets::trainer(), Vec3::new(0.0, 500.0, 0.0), 0.0, 50.0)
        .unwrap();
    w.step();
    let bytes = w.snapshot().to_bytes();
    assert_eq!(HEADER_LEN, 20);
    assert_eq!(CHECKSUM_LEN, 8);
    assert_eq!(&bytes[0..8], b"PFCSNAP\0");
    assert_eq!(MAGIC, *b"PFCSNAP\0");
    assert_eq!(
        u32::from_le_bytes(bytes[8..12].try_into().unwrap()),
        FORMAT_VERSION
    );
    let n = u64::from_le_bytes(bytes[12..20].try_into().unwrap()) as usize;
    assert_eq!(bytes.len(), 20 + n + 8);
    let stored = u64::from_le_bytes(bytes[20 + n..].try_into().unwrap());
    assert_eq!(stored, fnv1a64(&bytes[..20 + n]));
}

fn some_bytes() -> Vec<u8> {
    let mut w = World::default();
    w.spawn_trimmed(presets::trainer(), Vec3::new(0.0, 500.0, 0.0), 0.0, 50.0)
        .unwrap();
    for _ in 0..10 {
        w.step();
    }
    w.snapshot().to_bytes()
}

#[test]
fn bytes_of_another_version_are_refused_with_both_versions() {
    let mut bytes = some_bytes();
    bytes[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
    let e = WorldSnapshot::from_bytes(&bytes).unwrap_err();
    assert_eq!(
        e,
        SnapshotError::Version {
            expected: FORMAT_VERSION,
            found: FORMAT_VERSION + 1
        }
    );
    let msg = e.to_string();
    assert_eq!(msg, "snapshot format version 5, expected version 4");
}

/// Version 1 had no toe brakes in the inputs and no wheel states in the flight bodies, version 2
/// no contact reports and no per-aircraft winds, version 3 no impulse modes: their bytes are
/// refused by version, not misread.
#[test]
fn a_snapshot_from_before_the_brakes_is_refused_naming_its_version() {
    assert_eq!(FORMAT_VERSION, 4);
    for old in [1u32, 2, 3] {
        let mut bytes = some_bytes();
        bytes[8..12].copy_from_slice(&old.to_le_bytes());
        assert_eq!(
            WorldSnapshot::from_bytes(&bytes).unwrap_err(),
            SnapshotError::Version {
                expected: 4,
                found: old
            }
        );
    }
}

/// Each aircraft's impulse mode is saved (format 4): in a world that flies summed, one aircraft
/// switched to per point comes back per point from bytes, its neighbour summed, and the run
/// replays bit-identically (were the mode lost, the per-point one would round differently).
#[test]
fn each_aircraft_keeps_its_impulse_mode_through_the_bytes() {
    use pfc::rapier::ImpulseMode;
    let mut w = World::default();
    let (a, _) = w
        .spawn_trimmed(presets::trainer(), Vec3::new(0.0, 500.0, 0.0), 0.0, 50.0)
        .unwrap();
    let (b, _) = w
        .spawn_trimmed(presets::trainer(), Vec3::new(300.0, 500.0, 0.0), 0.0, 50.0)
        .unwrap();
    assert_eq!(w.flight(a).unwrap().impulse_mode(), ImpulseMode::Summed);
    w.flight_mut(b)
        .unwrap()
        .set_impulse_mode(ImpulseMode::PerPoint);
    w.step();
    let loaded = WorldSnapshot::from_bytes(&w.snapshot().to_bytes()).unwrap();
    let mut probe = World::default();
    probe.restore(&loaded);
    assert_eq!(probe.flight(a).unwrap().impulse_mode(), ImpulseMode::Summed);
    assert_eq!(
        probe.flight(b).unwrap().impulse_mode(),
        ImpulseMode::PerPoint
    );
    assert_bytes_replay_like_the_object(&mut w);
}

/// An aircraft's own wind is part of the saved state: a world restored from bytes has it back
/// and replays bit-identically.
#[test]
fn an_aircraft_wind_survives_the_bytes_and_replays() {
    let mut w = World::default();
    let (id, t) = w
        .spawn_trimmed(presets::trainer(), Vec3::new(0.0, 500.0, 0.0), 0.0, 50.0)
        .unwrap();
    let own = Vec3::new(4.0, 0.0, -2.5);
    w.set_aircraft_wind(id, own).unwrap();
    w.retrim(id, &t).unwrap();
    w.step();
    let loaded = WorldSnapshot::from_bytes(&w.snapshot().to_bytes()).unwrap();
    w.set_aircraft_wind(id, Vec3::zeros()).unwrap();
    w.restore(&loaded);
    assert_eq!(w.aircraft_wind(id).unwrap(), own);
    assert_bytes_replay_like_the_object(&mut w);
}

#[test]
fn a_truncated_buffer_is_refused_with_both_lengths() {
    let bytes = some_bytes();
    let len = bytes.len() as u64;
    let e = WorldSnapshot::from_bytes(&bytes[..bytes.len() - 1]).unwrap_err();
    assert_eq!(
        e,
        SnapshotError::Length {
            expected: len,
            found: len - 1
        }
    );
    assert!(
        e.to_string()
            .contains(&format!("expected {len} bytes, found {}", len - 1))
    );
    // Cut inside the header: the header-and-checksum minimum of 28 bytes is expected.
    for cut in [0, 5, 11, 19] {
        assert_eq!(
            WorldSnapshot::from_bytes(&bytes[..cut]).unwrap_err(),
            SnapshotError::Length {
                expected: 28,
                found: cut as u64
            },
            "cut at {cut}"
        );
    }
    // A byte too many is refused the same way.
    let mut longer = bytes.clone();
    longer.push(0);
    assert_eq!(
        WorldSnapshot::from_bytes(&longer).unwrap_err(),
        SnapshotError::Length {
            expected: len,
            found: len + 1
        }
    );
}

#[test]
fn a_flipped_bit_anywhere_in_the_payload_or_checksum_is_a_checksum_mismatch() {
    let bytes = some_bytes();
    // 97 positions spread over the payload and the checksum, one bit each.
    let span = bytes.len() - HEADER_LEN;
    for k in 0..97 {
        let at = HEADER_LEN + k * (span - 1) / 96;
        let mut bad = bytes.clone();
        bad[at] ^= 1 << (k % 8);
        match WorldSnapshot::from_bytes(&bad) {
            Err(SnapshotError::Checksum { expected, found }) => assert_ne!(expected, found),
            other => panic!("bit flipped at byte {at}: {other:?}"),
        }
    }
    let mut bad = bytes.clone();
    bad[HEADER_LEN + span / 2] ^= 0x10;
    let msg = WorldSnapshot::from_bytes(&bad).unwrap_err().to_string();
    assert!(msg.contains("checksum mismatch"), "{msg}");
}

#[test]
fn another_magic_is_not_a_snapshot() {
    let mut bytes = some_bytes();
    bytes[0] = b'X';
    assert_eq!(
        WorldSnapshot::from_bytes(&bytes).unwrap_err(),
        SnapshotError::Magic {
            found: *b"XFCSNAP\0"
        }
    );
}

#[test]
fn a_definition_that_no_longer_validates_is_refused_on_load() {
    // A trainer with a distinctive AGL smoothing time (valid), so that its bits can be found.
    let tau: Real = 0.432_101_23;
    let mut def = presets::trainer().def().clone();
    def.alt_agl_smoothing_tau = tau;
    let mut w = World::default();
    w.spawn_trimmed(
        def.validate().unwrap(),
        Vec3::new(0.0, 500.0, 0.0),
        0.0,
        50.0,
    )
    .unwrap();
    w.step();
    let mut bytes = w.snapshot().to_bytes();
    let pattern = tau.to_le_bytes();
    let at: Vec<usize> = bytes
        .windows(4)
        .enumerate()
        .filter(|(_, x)| *x == pattern)
        .map(|(i, _)| i)
        .collect();
    assert_eq!(
        at.len(),
        1,
        "the smoothing time is saved once, in the definition"
    );
    bytes[at[0]..at[0] + 4].copy_from_slice(&(-1.0 as Real).to_le_bytes());
    reseal(&mut bytes);
    let e = WorldSnapshot::from_bytes(&bytes).unwrap_err();
    let SnapshotError::Definition(d) = &e else {
        panic!("expected a definition error, got {e:?}");
    };
    assert!(d.to_string().contains("alt_agl_smoothing_tau"), "{d}");
    assert!(e.to_string().contains("no longer validates"), "{e}");
}

#[test]
fn the_loaded_aircraft_is_the_saved_one_and_nan_inputs_keep_their_bits() {
    let mut w = World::default();
    let (id, _) = w
        .spawn_trimmed(presets::trainer(), Vec3::new(0.0, 500.0, 0.0), 0.0, 50.0)
        .unwrap();
    w.step();
    // The caller's controls are stored as given (the tick cleans them): a NaN with a payload.
    let nan = Real::from_bits(0x7fc0_1234);
    let mut controls = w.inputs(id).unwrap().controls;
    controls.pitch = nan;
    w.set_controls(id, controls).unwrap();
    let original = w.flight(id).unwrap().aircraft().clone();
    let loaded = WorldSnapshot::from_bytes(&w.snapshot().to_bytes()).unwrap();
    let mut other = World::default();
    other.restore(&loaded);
    assert_eq!(**other.flight(id).unwrap().aircraft(), *original);
    assert_eq!(
        other.inputs(id).unwrap().controls.pitch.to_bits(),
        0x7fc0_1234
    );
}
