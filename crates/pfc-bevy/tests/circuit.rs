//! A flown circuit, as a person at the keyboard flies one: the trainer takes off from the runway's
//! threshold, climbs to 150 m, flies a left-hand circuit back to the runway heading (two 180° left
//! turns: 360° in all), descends on a 4° path, lands on the runway and brakes to a stop.
//!
//! The pilot sees what the `bevy_fly` HUD shows ([`FlightSignals`]: airspeed, altitude, heading,
//! bank, pitch, climb rate, throttle) and, for the runway, where the aircraft is (what a person
//! sees out of the window: the entity's `Transform`). It acts only through the keys of
//! [`pfc_bevy::keys`], pressed frame by frame: the stick keys give full deflection while held, so
//! each loop's command u in [−1, 1] is turned into key taps whose average is u (a first-order
//! sigma-delta: a key is down in the frames where the running sum of u crosses ½). The loops are
//! pfc-rapier's [`AttitudeHold`] (pitch and bank PID, tuned on the trainer) under simple
//! proportional-derivative laws for the altitude, the glide path, the heading and the runway's
//! centre line, and a proportional throttle for the airspeed.

mod common;

use bevy::ecs::message::Messages;
use bevy::prelude::*;
use common::*;
use pfc_bevy::keys::Keys;
use pfc_bevy::{Crash, FlightControls, Touchdown, on_runway};
use pfc_core::math::{Real, wrap_180};
use pfc_core::signals::Signals;
use pfc_rapier::pilot::{AttitudeHold, Pid};
use pfc_rapier::presets;
use pfc_rapier::world::{Spawn, gear_height};

/// Sea-level density of the International Standard Atmosphere, kg/m³ (the runway is at y = 0).
const RHO_SEA_LEVEL: Real = 1.225;
/// Standard gravity, m/s².
const G: Real = 9.81;
/// The rotation speed, as a multiple of the stall speed: a light aircraft's handbook rotates at
/// about 1.1–1.2 Vs.
const ROTATE_FACTOR: Real = 1.15;
/// The circuit's height, m.
const CIRCUIT_M: Real = 150.0;
/// The circuit's airspeed, km/h (45 m/s, 1.75 Vs).
const CIRCUIT_KMH: Real = 162.0;
/// The approach airspeed, km/h (34.7 m/s, 1.35 Vs).
const APPROACH_KMH: Real = 125.0;
/// Bank of the circuit's turns, deg (a standard circuit's 25–30°).
const TURN_BANK_DEG: Real = 25.0;
/// The downwind leg ends this far past the threshold (z = 0, the runway runs toward −Z), m: far
/// enough that the 4° path from 150 m starts after the turn onto final.
const BASE_Z_M: Real = 2_300.0;
/// Where the glide path meets the runway, m (300 m past the threshold).
const AIM_Z_M: Real = -300.0;
/// The glide path, deg.
const GLIDE_DEG: Real = 4.0;
/// Wheel height at which the flare starts, m.
const FLARE_M: Real = 6.0;
/// The largest sink rate the touchdown may have, m/s: the contact test's drop shows the trainer's
/// gear crashes by overload (5.4 g) at 3.1 m/s.
const MAX_SINK_MS: Real = 3.0;
/// The flight's time limit, s.
const MAX_FLIGHT_S: Real = 420.0;

/// What the pilot is doing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    Roll,
    Climb,
    TurnDownwind,
    Downwind,
    TurnFinal,
    Final,
    Flare,
    Rollout,
}

/// One stick axis as key taps: the keys' average over frames is the command.
#[derive(Default)]
struct Taps(Real);

impl Taps {
    /// −1, 0 or +1 this frame, for the command `u` (clamped to [−1, 1]).
    fn tap(&mut self, u: Real) -> i8 {
        self.0 += u.clamp(-1.0, 1.0);
        if self.0 >= 0.5 {
            self.0 -= 1.0;
            1
        } else if self.0 <= -0.5 {
            self.0 += 1.0;
            -1
        } else {
            0
        }
    }
}

/// The scripted pilot.
struct Pilot {
    phase: Phase,
    attitude: AttitudeHold,
    rudder: Pid,
    speed: Pid,
    taps: [Taps; 3],
    rotate_kmh: Real,
    gear_m: Real,
    flare_pitch_deg: Real,
}

impl Pilot {
    fn new(stall_ms: Real, gear_m: Real) -> Self {
        Self {
            phase: Phase::Roll,
            attitude: AttitudeHold::default(),
            // Runway heading on the pedals (rudder and nose wheel): pfc-rapier's takeoff gains.
            rudder: Pid::new(0.1, 0.1, 0.15, 1.0),
            // Throttle per km/h of airspeed error, and its integral.
            speed: Pid::new(0.03, 0.01, 0.0, 0.6),
            taps: Default::default(),
            rotate_kmh: ROTATE_FACTOR * stall_ms * 3.6,
            gear_m,
            flare_pitch_deg: 0.0,
        }
    }

    /// The keys of this frame, from the signals and the position (x, z), m.
    fn keys(&mut self, s: &Signals, x: Real, z: Real, on_ground: bool) -> Keys {
        let wheels_m = s.altitude_m - self.gear_m;
        let heading_to = |target: Real| wrap_180(target - s.heading_deg);
        // Altitude hold: pitch for the height error and the climb rate.
        let hold =
            |h: Real| (2.0 + 0.15 * (h - s.altitude_m) - 1.5 * s.climb_rate_ms).clamp(-6.0, 10.0);
        let level_bank =
            |target: Real| (1.5 * heading_to(target)).clamp(-TURN_BANK_DEG, TURN_BANK_DEG);
        self.phase = match self.phase {
            Phase::Roll if s.airspeed_kmh >= self.rotate_kmh => Phase::Climb,
            Phase::Climb if s.altitude_m >= CIRCUIT_M - 10.0 => Phase::TurnDownwind,
            Phase::TurnDownwind if heading_to(180.0).abs() < 20.0 => Phase::Downwind,
            Phase::Downwind if z >= BASE_Z_M => Phase::TurnFinal,
            Phase::TurnFinal if heading_to(0.0).abs() < 20.0 => Phase::Final,
            Phase::Final if wheels_m < FLARE_M => {
                self.flare_pitch_deg = s.pitch_deg;
                Phase::Flare
            }
            Phase::Flare if on_ground => Phase::Rollout,
            p => p,
        };
        // (pitch target deg or a direct pitch input, bank target deg, throttle target, yaw input,
        // brakes)
        let dt = DT;
        let (pitch, bank, throttle, yaw, brakes) = match self.phase {
            Phase::Roll => (
                None,
                0.0,
                1.0,
                self.rudder.update(heading_to(0.0), dt),
                false,
            ),
            Phase::Climb => (Some(8.0), level_bank(0.0).clamp(-5.0, 5.0), 1.0, 0.0, false),
            Phase::TurnDownwind | Phase::TurnFinal => {
                let t = self.speed_throttle(s, CIRCUIT_KMH);
                (Some(hold(CIRCUIT_M)), -TURN_BANK_DEG, t, 0.0, false)
            }
            Phase::Downwind => {
                let t = self.speed_throttle(s, CIRCUIT_KMH);
                (Some(hold(CIRCUIT_M)), level_bank(180.0), t, 0.0, false)
            }
            Phase::Final => {
                // The centre line (x = 0): 0.15° of intercept per metre off, up to 20°.
                let track = (-0.15 * x).clamp(-20.0, 20.0);
                let path_m = ((z - AIM_Z_M) * GLIDE_DEG.to_radians().tan()).clamp(0.0, CIRCUIT_M);
                let sink = -APPROACH_KMH / 3.6 * GLIDE_DEG.to_radians().sin();
                let p = (1.0 + 0.3 * (path_m - s.altitude_m) + 2.0 * (sink - s.climb_rate_ms))
                    .clamp(-8.0, 10.0);
                let t = self.speed_throttle(s, APPROACH_KMH);
                let b = (2.0 * heading_to(track)).clamp(-15.0, 15.0);
                (Some(p), b, t, 0.0, false)
            }
            Phase::Flare => {
                // Idle, and the sink rate down to 0.4 m/s as the wheels near the runway.
                let sink = -(0.3 * wheels_m).max(0.4);
                let p = (self.flare_pitch_deg + 3.0 * (sink - s.climb_rate_ms)).clamp(-2.0, 12.0);
                (
                    Some(p),
                    (2.0 * heading_to(0.0)).clamp(-5.0, 5.0),
                    0.0,
                    0.0,
                    false,
                )
            }
            Phase::Rollout => (
                None,
                0.0,
                0.0,
                self.rudder.update(heading_to(0.0), dt),
                true,
            ),
        };
        let (pitch_u, roll_u) = match pitch {
            Some(p) => self.attitude.update(s, p, bank, dt),
            None => {
                let (_, roll) = self.attitude.update(s, s.pitch_deg, bank, dt);
                // A little back pressure on the roll, none once down.
                let back = if self.phase == Phase::Roll { 0.1 } else { 0.0 };
                (back, roll)
            }
        };
        let [p, r, y] = [
            self.taps[0].tap(pitch_u),
            self.taps[1].tap(roll_u),
            self.taps[2].tap(yaw),
        ];
        // The throttle keys, held while the lever is off its target by more than a frame's move.
        let band = 0.01;
        Keys {
            nose_up: p > 0,
            nose_down: p < 0,
            roll_left: r < 0,
            roll_right: r > 0,
            yaw_left: y < 0,
            yaw_right: y > 0,
            throttle_up: s.throttle < throttle - band,
            throttle_down: s.throttle > throttle + band,
            brakes,
            ..Default::default()
        }
    }

    /// The throttle that holds `kmh`.
    fn speed_throttle(&mut self, s: &Signals, kmh: Real) -> Real {
        (0.55 + self.speed.update(kmh - s.airspeed_kmh, DT)).clamp(0.0, 1.0)
    }
}

/// The trainer's stall speed in closed form, m/s: level flight at the wing's maximum lift,
/// Vs = √(2·m·g / (ρ·Σ Cl_max·S)), summed over the wing's panels (both sides of each mirrored
/// one), with each panel's Cl_max = a·(αs+ − α0) of the spec lift model (docs/model.md §2.4:
/// 1.5708 for the trainer's, whose ΣCl_max·S = 25.447 m²).
fn stall_speed_ms() -> Real {
    let def = presets::trainer();
    let d = def.def();
    let cl_s: Real = d
        .surfaces
        .iter()
        .filter(|s| s.name == "wing_inner" || s.name == "aileron")
        .map(|s| {
            let cl_max = s.lift_slope * (s.stall_angle_high_deg - s.zero_lift_aoa_deg).to_radians();
            let sides = if s.mirror { 2.0 } else { 1.0 };
            cl_max * s.chord * s.span * sides
        })
        .sum();
    assert!((cl_s - 25.447).abs() < 0.01, "ΣCl_max·S = {cl_s}");
    (2.0 * d.mass * G / (RHO_SEA_LEVEL * cl_s)).sqrt()
}

#[test]
fn the_trainer_flies_a_circuit_and_lands_on_the_runway() {
    let def = presets::trainer();
    let gear_m = gear_height(&def);
    let stall = stall_speed_ms();
    // 2·1043·9.81 / (1.225·25.447) = 656.4 m²/s²: Vs = 25.62 m/s.
    assert!((stall - 25.62).abs() < 0.01, "Vs = {stall}");
    let mut app = app(Sched::PostUpdate);
    let e = {
        let world = app.world_mut();
        let mut commands = world.commands();
        let e = pfc_bevy::spawn_aircraft(&mut commands, def, &Spawn::on_runway(gear_m));
        world.flush();
        e
    };
    let mut pilot = Pilot::new(stall, gear_m);
    let (mut touchdowns, mut crashes) = (Vec::new(), Vec::new());
    let mut liftoff_kmh = None;
    let mut was_on_ground = true;
    let (mut turned_deg, mut net_turn_deg, mut last_heading) = (0.0, 0.0, None);
    let mut max_height: Real = 0.0;
    let mut stopped_frames = 0;
    let frames = (MAX_FLIGHT_S / DT) as usize;
    for _ in 0..frames {
        let s = signals(&app, e);
        let at = app.world().get::<Transform>(e).unwrap().translation;
        let on_ground = s.weight_on_wheels > 0.5;
        if was_on_ground && !on_ground && pilot.phase == Phase::Climb {
            // The last time the wheels left the runway before the climb goes on.
            liftoff_kmh = Some(s.airspeed_kmh);
        }
        was_on_ground = on_ground;
        if !on_ground {
            if let Some(h) = last_heading {
                let d = wrap_180(s.heading_deg - h);
                turned_deg += d.abs();
                net_turn_deg += d;
            }
            last_heading = Some(s.heading_deg);
        }
        max_height = max_height.max(s.altitude_m);
        let keys = pilot.keys(&s, at.x, at.z, on_ground);
        {
            let mut c = app.world_mut().get_mut::<FlightControls>(e).unwrap();
            keys.input().apply(DT, &mut c.0.controls);
        }
        app.update();
        let world = app.world_mut();
        let p = world.get::<Transform>(e).unwrap().translation;
        let new: Vec<_> = world
            .resource_mut::<Messages<Touchdown>>()
            .drain()
            .collect();
        touchdowns.extend(new.into_iter().map(|t| (t.touchdown, p)));
        crashes.extend(world.resource_mut::<Messages<Crash>>().drain());
        if pilot.phase == Phase::Rollout && s.groundspeed_kmh / 3.6 < 1.0 {
            stopped_frames += 1;
            if stopped_frames > 60 {
                break;
            }
        }
    }
    let s = signals(&app, e);
    let end = app.world().get::<Transform>(e).unwrap().translation;
    let report = format!(
        "phase {:?}, at ({:.0}, {:.1}, {:.0}) m, {:.0} km/h, heading {:.0}, top {max_height:.0} m, \
         turned {turned_deg:.0} deg (net {net_turn_deg:.0}), touchdowns {touchdowns:?}, \
         crashes {crashes:?}, time {:.0} s",
        pilot.phase,
        end.x,
        end.y,
        end.z,
        s.groundspeed_kmh,
        s.heading_deg,
        app.world().resource::<pfc_bevy::FlightClock>().time_s,
    );
    eprintln!("{report}; liftoff {liftoff_kmh:?} km/h, Vs {stall} m/s");
    assert!(crashes.is_empty(), "{report}");
    // Liftoff between 1.0 and 1.4 Vs (the airspeed is in km/h).
    let liftoff = liftoff_kmh.expect(&report) / 3.6;
    assert!(
        (1.0..=1.4).contains(&(liftoff / stall)),
        "liftoff at {liftoff} m/s = {} Vs; {report}",
        liftoff / stall
    );
    assert!(max_height >= CIRCUIT_M - 10.0, "{report}");
    // Two 180° left turns back to the runway heading: at least 360° turned, −360° net.
    assert!(turned_deg >= 360.0, "{report}");
    assert!((net_turn_deg + 360.0).abs() < 15.0, "{report}");
    // One touchdown, gentle, on the runway.
    assert_eq!(touchdowns.len(), 1, "{report}");
    let (t, p) = touchdowns[0];
    assert!(t.sink_rate_ms < MAX_SINK_MS, "{t:?}; {report}");
    assert!(on_runway(p.x, p.z), "touchdown at {p:?}; {report}");
    // Stopped, on the runway.
    assert!(s.groundspeed_kmh / 3.6 < 1.0, "{report}");
    assert!(on_runway(end.x, end.z), "{report}");
}
