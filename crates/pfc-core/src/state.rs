//! What the tick reads and writes: the body, the inputs, the state carried between ticks and the
//! output, with the tick's named constants. The `model` module re-exports every item, and documents
//! the tick that uses them.

use alloc::vec::Vec;

use crate::aircraft::Aircraft;
use crate::controls::ControlInputs;
use crate::engine::EngineState;
use crate::guards::GuardReport;
use crate::math::{Quat, Real, Vec3};
use crate::signals::Signals;
use crate::wind::{WeatherSource, WindState};

/// Below this airspeed no aerodynamic force is computed, m/s (docs/model.md §5).
pub const MIN_AERO_AIRSPEED: Real = 1.0;
/// Longest tick the model integrates, s: a longer `dt` is shortened to it (a NaN or negative one
/// becomes 0). A tick is one explicit step of the flight model; a physics engine runs ticks of
/// milliseconds, so a second is already far beyond any real one. An unbounded `dt` overflowed the
/// gust clock to infinity (its sines to NaN) and each impulse `F·dt` beyond `f32::MAX`, found by
/// the fuzzer (`fuzz/regressions/model_step/`).
pub const MAX_TICK_DT: Real = 1.0;
/// Standard gravity used by the gLoad signal and by the worlds pfc builds, m/s².
pub const GRAVITY: Real = 9.81;
/// Smoothing factor of the gLoad signal per tick.
pub const G_LOAD_SMOOTHING: Real = 0.1;
/// m/s to km/h.
pub const MS_TO_KMH: Real = 3.6;
/// RPM to propeller degrees per second; defined with the engines, re-exported here.
pub use crate::engine::RPM_TO_DEG_PER_S;

/// The rigid body as the physics engine sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BodyState {
    /// World position of the body origin, m.
    pub position: Vec3,
    /// Orientation, body to world.
    pub orientation: Quat,
    /// Velocity of the centre of mass, world frame, m/s.
    pub linear_velocity: Vec3,
    /// Angular velocity, world frame, rad/s.
    pub angular_velocity: Vec3,
}

impl Default for BodyState {
    fn default() -> Self {
        Self {
            position: Vec3::zeros(),
            orientation: Quat::identity(),
            linear_velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
        }
    }
}

/// What the game or agent commands this tick.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Inputs {
    /// Stick, pedals, throttle and flap lever.
    pub controls: ControlInputs,
    /// Hull health, 0 (wrecked) to 1 (undamaged): scales thrust.
    pub hull_health: Real,
    /// The aircraft is destroyed: no thrust, RPM snaps to 0.
    pub destroyed: bool,
    /// Bit `i` set: engine `i` has failed.
    pub failed_engines: u32,
}

impl Default for Inputs {
    fn default() -> Self {
        Self {
            controls: ControlInputs::default(),
            hull_health: 1.0,
            destroyed: false,
            failed_engines: 0,
        }
    }
}

/// The surroundings the tick needs from the caller.
pub struct Environment<'a> {
    /// The steady-wind source.
    pub weather: &'a mut dyn WeatherSource,
    /// Height above the ground directly below the body origin, m (raw: the tick smooths it).
    pub agl: Real,
}

/// One impulse to apply at a world point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Impulse {
    /// Impulse, N·s, world frame.
    pub impulse: Vec3,
    /// Where to apply it, world frame, m.
    pub point: Vec3,
}

/// What one panel did this tick. Its extent (the corners a debug draw outlines) comes on demand from
/// [`Output::panel_corners`], so that ticks nobody draws do not pay for it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SurfaceDebug {
    /// Angle of attack, deg.
    pub alpha_deg: Real,
    /// Control deflection, deg.
    pub deflection_deg: Real,
    /// Lift coefficient.
    pub cl: Real,
    /// Drag coefficient.
    pub cd: Real,
    /// Pitching-moment coefficient.
    pub cm: Real,
    /// Airspeed at the panel, m/s.
    pub airspeed: Real,
    /// Aerodynamic force, N, world frame.
    pub force: Vec3,
    /// Panel centre, world frame, m.
    pub point: Vec3,
    /// The panel's lift model says it is stalled this tick: for the spec model the effective angle
    /// α_eff = α + δ·E outside [αs−, αs+] (docs/model.md §2.1), for Khan & Nahon α outside its
    /// flap-shifted stall angles [αs−', αs+'] (docs/model.md §2.2). False when the panel makes no
    /// force (below [`MIN_AERO_AIRSPEED`]).
    pub stalled: bool,
}

/// The per-aircraft state the model carries between ticks.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct State {
    /// Simulation time, s.
    pub time: Real,
    /// Engines.
    pub engines: Vec<EngineState>,
    /// Inputs after shaping (what the surfaces and engines act on).
    pub applied: ControlInputs,
    /// Current flap angle, deg.
    pub flap_angle_deg: Real,
    /// Wind sampling and gust clock.
    pub wind: WindState,
    /// Smoothed AGL, m (`None` before the first tick).
    pub agl_smoothed: Option<Real>,
    /// Smoothed load factor, g.
    pub g_load: Real,
    /// Ground velocity at the previous tick, m/s.
    pub prev_velocity: Option<Vec3>,
    /// The last published signals.
    pub signals: Signals,
}

impl State {
    /// The state at rest: RPM 0, flaps up, gLoad 1.
    pub fn new(aircraft: &Aircraft) -> Self {
        let n = aircraft.engine_count();
        Self {
            time: 0.0,
            engines: alloc::vec![EngineState::default(); n],
            applied: ControlInputs::default(),
            flap_angle_deg: 0.0,
            wind: WindState::default(),
            agl_smoothed: None,
            g_load: 1.0,
            prev_velocity: None,
            signals: Signals::new(n),
        }
    }

    /// The same, with a gust phase offset so that many aircraft do not gust in lockstep.
    pub fn with_gust_seed(aircraft: &Aircraft, gust_seed: Real) -> Self {
        let mut s = Self::new(aircraft);
        s.wind.gust_seed = gust_seed;
        s
    }

    /// Forget the smoothed AGL and gLoad and the previous velocity, so that a teleport does not
    /// show up as a spike in the signals: the next tick starts the smoothing afresh (AGL from its
    /// raw value, gLoad from 1 g, no acceleration measured).
    pub fn restart_smoothing(&mut self) {
        self.agl_smoothed = None;
        self.prev_velocity = None;
        self.g_load = 1.0;
    }

    /// Run every engine at `rpm` rev/min, as a governed engine holds it.
    pub fn set_engine_rpm(&mut self, rpm: Real) {
        for e in self.engines.iter_mut() {
            e.rpm = rpm;
        }
    }

    /// Settle the engines and the controls of a trimmed start: every engine at `rpm` rev/min, the
    /// shaped inputs already at `controls` (no slew from rest) and the flaps at `flap_angle_deg`.
    pub fn settle_trimmed(&mut self, rpm: Real, controls: ControlInputs, flap_angle_deg: Real) {
        self.set_engine_rpm(rpm);
        self.applied = controls;
        self.flap_angle_deg = flap_angle_deg;
    }
}

/// Everything one tick produces. Allocate it once with [`Output::new`] and reuse it.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Output {
    /// One impulse per panel, then the fuselage drag, then one per engine. Zero where nothing acts.
    pub impulses: Vec<Impulse>,
    /// Sum of the pure couples times dt, N·m·s, world frame: the Khan & Nahon pitching moments
    /// and, with the propeller engine model, its reaction and gyroscopic torques.
    pub torque_impulse: Vec3,
    /// The guarded linear velocity, m/s: write it back when `guard.velocity_changed()`.
    pub linear_velocity: Vec3,
    /// The guarded and damped angular velocity, rad/s: write it back every tick.
    pub angular_velocity: Vec3,
    /// The guarded angular velocity before damping, rad/s. A caller that applies the impulses
    /// first and the damping after, as pfc-rapier does (`ω ← (ω_guarded + Δω)·damping_multiplier`),
    /// writes this back with `linear_velocity` when `guard.velocity_changed()`.
    pub guarded_angular_velocity: Vec3,
    /// The damping multiplier this tick applied to the angular velocity.
    pub damping_multiplier: Real,
    /// Total thrust, N.
    pub thrust: Real,
    /// Each engine's thrust, N.
    pub engine_thrust: Vec<Real>,
    /// Wind at the aircraft, m/s, world frame.
    pub wind: Vec3,
    /// Airspeed vector at the centre of mass (velocity relative to the air, clamped), m/s, world.
    pub airspeed: Vec3,
    /// Air density, kg/m³.
    pub density: Real,
    /// Sum of all aerodynamic forces (surfaces and fuselage), N, world frame.
    pub aero_force: Vec3,
    /// What the guards did.
    pub guard: GuardReport,
    /// Per-panel debug data, in the order of [`Aircraft::panels`].
    pub surfaces: Vec<SurfaceDebug>,
    /// The body orientation the last tick that ran used (body to world, renormalized by the guard).
    pub orientation: Quat,
    /// False when the tick was skipped by a guard reset.
    pub ran: bool,
}

impl Output {
    /// Buffers sized for `aircraft`.
    pub fn new(aircraft: &Aircraft) -> Self {
        let panels = aircraft.panels().len();
        let engines = aircraft.engine_count();
        Self {
            impulses: alloc::vec![Impulse::default(); panels + 1 + engines],
            torque_impulse: Vec3::zeros(),
            linear_velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            guarded_angular_velocity: Vec3::zeros(),
            damping_multiplier: 1.0,
            thrust: 0.0,
            engine_thrust: alloc::vec![0.0; engines],
            wind: Vec3::zeros(),
            airspeed: Vec3::zeros(),
            density: 0.0,
            aero_force: Vec3::zeros(),
            guard: GuardReport::default(),
            surfaces: alloc::vec![SurfaceDebug::default(); panels],
            orientation: Quat::identity(),
            ran: false,
        }
    }

    /// The extent of panel `i` at the last tick's pose, world frame, m: the quad centre ± chord/2 ±
    /// span/2, in outline order (docs/model.md §2.3). `aircraft` must be the one this output belongs to.
    ///
    /// ```
    /// use pfc_core::aircraft::{AircraftDef, SurfaceDef};
    /// use pfc_core::model::{step, BodyState, Environment, Inputs, Output, State};
    /// use pfc_core::wind::ConstantWind;
    /// use pfc_core::math::Vec3;
    /// let mut def = AircraftDef::default();
    /// def.surfaces.push(SurfaceDef { position: [4.0, 0.0, 0.0], chord: 1.5, span: 5.5, ..Default::default() });
    /// let aircraft = def.validate().unwrap();
    /// let (mut state, mut out) = (State::new(&aircraft), Output::new(&aircraft));
    /// let body = BodyState { position: Vec3::new(0.0, 500.0, 0.0), ..Default::default() };
    /// let mut calm = ConstantWind::calm();
    /// let mut env = Environment { weather: &mut calm, agl: 500.0 };
    /// step(&aircraft, &mut state, &body, &Inputs::default(), &mut env, 1.0 / 60.0, &mut out);
    /// // Level: chord along −Z, span along +X, centred on the panel at (4, 500, 0).
    /// let c = out.panel_corners(&aircraft, 0);
    /// assert!((c[0] - Vec3::new(4.0 + 2.75, 500.0, -0.75)).norm() < 1e-5);
    /// assert!((c[2] - Vec3::new(4.0 - 2.75, 500.0, 0.75)).norm() < 1e-5);
    /// ```
    pub fn panel_corners(&self, aircraft: &Aircraft, i: usize) -> [Vec3; 4] {
        let p = &aircraft.panels()[i];
        let point = self.surfaces[i].point;
        let (hc, hs) = (
            self.orientation * p.half_chord,
            self.orientation * p.half_span,
        );
        [
            point + hc + hs,
            point + hc - hs,
            point - hc - hs,
            point - hc + hs,
        ]
    }

    pub(crate) fn clear_forces(&mut self) {
        for i in self.impulses.iter_mut() {
            i.impulse = Vec3::zeros();
        }
        self.torque_impulse = Vec3::zeros();
        self.aero_force = Vec3::zeros();
        self.thrust = 0.0;
        for t in self.engine_thrust.iter_mut() {
            *t = 0.0;
        }
    }
}
