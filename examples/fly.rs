//! Fly the trainer from the runway: full-throttle takeoff, climb to 300 m, a 180° turn, cruise.
//!
//! `cargo run --release --example fly`
//!
//! Prints the main signals once per simulated second.

use pfc::rapier::pilot::{MissionConfig, Phase, ScriptedFlight};
use pfc::rapier::world::gear_height;
use pfc::rapier::{Spawn, World, presets};

/// Give up after this much simulated time, s.
const MAX_TIME_S: f64 = 300.0;
/// Keep cruising this long after the turn, s.
const CRUISE_TIME_S: f64 = 10.0;

fn main() -> Result<(), pfc::rapier::Error> {
    let trainer = presets::load("trainer")?;
    let mut world = World::default();
    let id = world.spawn(trainer.clone(), &Spawn::on_runway(gear_height(&trainer)));
    let mut pilot = ScriptedFlight::new(MissionConfig::default());
    let dt = world.dt();
    let per_second = (1.0 / dt).round() as u64;

    println!(
        "{:>5} {:>8} {:>8} {:>8} {:>9} {:>7} {:>7} {:>7} {:>8} {:>6}",
        "t s", "phase", "alt m", "AGL m", "IAS km/h", "climb", "pitch", "bank", "heading", "RPM"
    );
    let mut cruise_since = None;
    while world.time() < MAX_TIME_S {
        let controls = pilot.update(world.signals(id)?, dt);
        world.set_controls(id, controls)?;
        world.step();
        let s = world.signals(id)?;
        if world.steps() % per_second == 0 {
            println!(
                "{:>5.0} {:>8} {:>8.1} {:>8.1} {:>9.1} {:>7.2} {:>7.1} {:>7.1} {:>8.1} {:>6.0}",
                world.time(),
                pilot.phase().name(),
                s.altitude_m,
                s.altitude_agl_m,
                s.airspeed_kmh,
                s.climb_rate_ms,
                s.pitch_deg,
                s.bank_deg,
                s.heading_deg,
                s.rpm * trainer.def().engine.max_rpm,
            );
        }
        if pilot.phase() == Phase::Cruise {
            let since = *cruise_since.get_or_insert(world.time());
            if world.time() - since >= CRUISE_TIME_S {
                break;
            }
        }
    }
    Ok(())
}
