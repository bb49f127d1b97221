//! The tick: one documented function that runs the whole flight model once.
//!
//! # Pipeline order
//!
//! [`step`] runs these stages, in this order, every tick, one private function each:
//!
//! 1. **Guards** ([`crate::guards`]): a NaN or absurd state resets the velocities and ends the tick;
//!    a teleport spike is clamped to 600 m/s and 40 rad/s; `dt` is made safe (0 when NaN or
//!    negative, at most [`MAX_TICK_DT`]).
//! 2. **Controls** ([`crate::controls`]): inputs clamped, optionally slew-limited, flap ramp.
//! 3. **Environment**: smoothed AGL, air density ([`crate::atmosphere`]).
//! 4. **Wind** ([`crate::wind`]): the steady wind (read at 2 Hz) plus gusts; airspeed = ground
//!    velocity − wind, clamped to 400 m/s for the aerodynamics.
//! 5. **Engines** ([`crate::engine`], [`crate::propeller`]): RPM, then thrust along the nose at
//!    each mount; the propeller model takes the thrust and its reaction and gyroscopic torques at
//!    the RPM the tick starts with, then steps the RPM, and gives each engine's slipstream
//!    ([`crate::slipstream::Wake`]) from that thrust and its absorbed torque.
//! 6. **Airflow and surfaces** ([`crate::aero`]), when the airspeed exceeds [`MIN_AERO_AIRSPEED`]:
//!    each panel's airflow (plus the slipstream on the panels behind a propeller,
//!    [`crate::slipstream`]), its force as an impulse `F·dt` at its world position, plus the Khan &
//!    Nahon pitching moments.
//! 7. **Fuselage drag** ([`crate::damping::fuselage_drag`]) at the centre of mass.
//! 8. **Angular damping** ([`crate::damping`]): the multiplier for the angular velocity.
//! 9. **Signals** ([`crate::signals`]): computed from this tick's state and sanitized.
//!
//! The static engines depend only on the controls; the propeller engines also read the air density
//! and the airspeed along the shaft, so the engines run after the wind. Nothing before them reads
//! what they write, and nothing after them but the airflow stage (the propeller's slipstream), the
//! signals and the torque sum, so the static model's numbers are the same as when it ran right
//! after the controls
//! (`crates/pfc-core/tests/engine.rs` checks them bit for bit). The propeller's torques join the
//! Khan & Nahon couples in [`Output::torque_impulse`] after stage 7.
//!
//! # Cost
//!
//! A tick of an 8-panel aircraft takes a few hundred nanoseconds (`benches/core_bench.rs`). Panels go
//! eight at a time: the angles of attack, the forces, their rotation to the world and the world
//! points run side by side in vector registers; the lift models, which branch, run one panel at a
//! time (the spec model's attached flow runs in the lanes too). The numbers are those of
//! [`crate::aero::surface_force`] panel by panel, bit for bit (`tests/tick.rs` checks). The tick
//! calls no libm function in ordinary flight: its trigonometry is [`crate::math`]'s polynomials.
//!
//! The caller then writes the guarded velocities back to its body when [`crate::guards::GuardReport`] says so,
//! sets the damped angular velocity, applies the impulses and steps its physics. That is what
//! `pfc-rapier` does; any other engine can do the same.
//!
//! # Frames and units
//!
//! World: +Y up, gravity −Y. Body: +X right, +Y up, −Z forward. Positions m, velocities m/s (the
//! linear velocity is the centre of mass'), angular velocity rad/s in the world frame, impulses N·s.

use crate::aero;
use crate::aircraft::{Aircraft, AircraftDef, AirflowMode};
use crate::controls::{self, ControlInputs};
use crate::damping;
use crate::engine::{self, EngineCommand, MAX_ENGINES};
use crate::guards;
use crate::lanes::{LaneFlow, Mat3, TickFrame};
use crate::math::{self, Quat, Real, Vec3};
use crate::panel::LANES;
use crate::propeller::{self, Propeller, ShaftAir};
use crate::signals::safe_num;
use crate::slipstream::{Slipstream, Wake};
use crate::wind::WeatherSource;

pub use crate::state::{
    BodyState, Environment, G_LOAD_SMOOTHING, GRAVITY, Impulse, Inputs, MAX_TICK_DT,
    MIN_AERO_AIRSPEED, MS_TO_KMH, Output, RPM_TO_DEG_PER_S, State, SurfaceDebug,
};

/// Recompute `state`'s signals for the body state `body` (after a teleport or a trim) without
/// advancing anything else: a copy of the state runs one tick of `dt` s with the weather source
/// frozen (the last steady wind sampled; calm if none was), at height above ground `agl` m, and
/// only its [`crate::signals::Signals`] are kept. The engines, the wind and gust clocks, the smoothing and the time
/// of `state` are untouched.
pub fn refresh_signals(
    aircraft: &Aircraft,
    state: &mut State,
    body: &BodyState,
    inputs: &Inputs,
    agl: Real,
    dt: Real,
) {
    let mut copy = state.clone();
    copy.wind.freeze_source();
    let mut out = Output::new(aircraft);
    let mut calm = crate::wind::ConstantWind::calm();
    let mut env = Environment {
        weather: &mut calm,
        agl,
    };
    step(aircraft, &mut copy, body, inputs, &mut env, dt, &mut out);
    state.signals = copy.signals;
}

/// Engines whose wakes fit the small stack buffer of [`step`] (most aircraft have one to four);
/// more take the buffer of [`MAX_ENGINES`].
const FEW_ENGINES: usize = 4;

/// Run the flight model for one tick of `dt` seconds (a NaN or negative `dt` counts as 0, one
/// above [`MAX_TICK_DT`] as that). See the [module docs](self) for the order.
///
/// `out` must come from [`Output::new`] for the same aircraft; `state` from [`State::new`].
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
/// let body = BodyState { position: Vec3::new(0.0, 500.0, 0.0),
///                        linear_velocity: Vec3::new(0.0, -2.0, -50.0), ..Default::default() };
/// let mut calm = ConstantWind::calm();
/// let mut env = Environment { weather: &mut calm, agl: 500.0 };
/// step(&aircraft, &mut state, &body, &Inputs::default(), &mut env, 1.0 / 60.0, &mut out);
/// assert!(out.aero_force.y > 0.0);                      // the wings lift
/// assert!((out.impulses[0].impulse.y - out.impulses[1].impulse.y).abs() < 1e-3); // symmetric pair
/// assert!((state.signals.airspeed_kmh - 3.6 * 2504f32.sqrt()).abs() < 1e-3);
/// ```
pub fn step(
    aircraft: &Aircraft,
    state: &mut State,
    body: &BodyState,
    inputs: &Inputs,
    env: &mut Environment<'_>,
    dt: Real,
    out: &mut Output,
) {
    let def = aircraft.def();
    let Some(tick) = guard(state, body, dt, out) else {
        return;
    };
    let (applied, flap_rad) = shape_controls(def, state, &inputs.controls, tick.dt);
    let (agl, raw_agl, rho) = environment(def, state, env.agl, &tick, out);
    let air = wind_and_airspeed(def, state, env.weather, raw_agl, &tick, out);
    // Each engine's wake, when panels are in the propellers' slipstream (stage 5 fills them in).
    let slipstream = aircraft.propeller().and_then(Propeller::slipstream);
    // Slots on the stack, zeroed every tick: four for the usual aircraft (12 bytes each), all
    // `MAX_ENGINES` only for more engines (zeroing 32 slots was a 384-byte `memset` per tick).
    let (mut few_slots, mut wake_slots);
    let n_engines = aircraft.engine_count();
    let wakes: &mut [Wake] = match slipstream {
        Some(_) if n_engines <= FEW_ENGINES => {
            few_slots = [Wake::default(); FEW_ENGINES];
            &mut few_slots[..n_engines]
        }
        Some(_) => {
            wake_slots = [Wake::default(); MAX_ENGINES];
            &mut wake_slots[..n_engines]
        }
        None => &mut [],
    };
    let (mean_rpm, engine_torque) = run_engines(
        aircraft, state, inputs, &applied, &tick, &air, rho, wakes, out,
    );
    let wash = slipstream.map(|s| (s, &*wakes));
    let (total, torque_body) = surfaces(aircraft, &applied, flap_rad, &tick, &air, rho, wash, out);
    fuselage_drag(aircraft, &tick, &air, rho, total, torque_body, out);
    if let Some(torque) = engine_torque {
        out.torque_impulse += torque * tick.dt;
    }
    angular_damping(def, &tick, air.speed, out);
    update_signals(
        aircraft,
        state,
        &tick.position,
        tick.rotation.matrix(),
        tick.v,
        air.body,
        air.speed,
        agl,
        mean_rpm,
        tick.dt,
    );
}

/// The guarded body of one tick that runs.
struct Tick {
    /// Guarded linear velocity of the centre of mass, world, m/s.
    v: Vec3,
    /// Guarded angular velocity, world, rad/s.
    w: Vec3,
    /// Renormalized orientation, body to world.
    q: Quat,
    /// The same as a rotation matrix: half the arithmetic of a quaternion rotation, for the points,
    /// the engine axis and the attitude signals.
    rotation: nalgebra::Rotation3<Real>,
    /// World position of the body origin, m.
    position: Vec3,
    /// Tick length, s (0 for a NaN or negative `dt`, at most [`MAX_TICK_DT`]).
    dt: Real,
}

/// The airspeed of one tick.
struct Air {
    /// Velocity relative to the air, clamped, world, m/s.
    world: Vec3,
    /// The same in the body frame, m/s.
    body: Vec3,
    /// Its length, m/s.
    speed: Real,
    /// World to body.
    q_inv: Quat,
}

/// Stage 1, guards ([`guards::guard_body_oriented`]). `None` when a NaN or absurd state reset the
/// velocities: the tick ends there with no force.
fn guard(state: &mut State, body: &BodyState, dt: Real, out: &mut Output) -> Option<Tick> {
    let (v, w, orientation, guard) = guards::guard_body_oriented(
        &body.position,
        &body.orientation,
        body.linear_velocity,
        body.angular_velocity,
    );
    out.guard = guard;
    out.linear_velocity = v;
    out.guarded_angular_velocity = w;
    let Some(q) = orientation else {
        out.clear_forces();
        out.angular_velocity = Vec3::zeros();
        out.guarded_angular_velocity = Vec3::zeros();
        out.damping_multiplier = 1.0;
        out.ran = false;
        state.prev_velocity = None;
        return None;
    };
    out.ran = true;
    out.orientation = q;
    let dt = if dt.is_finite() && dt > 0.0 {
        dt.min(MAX_TICK_DT)
    } else {
        0.0
    };
    state.time += dt;
    Some(Tick {
        v,
        w,
        q,
        rotation: q.to_rotation_matrix(),
        position: body.position,
        dt,
    })
}

/// Stage 2, controls: clamp, shape and ramp the flaps. Returns the applied inputs and the flap
/// angle, rad.
fn shape_controls(
    def: &AircraftDef,
    state: &mut State,
    controls: &ControlInputs,
    dt: Real,
) -> (ControlInputs, Real) {
    let command = controls.clamped();
    state.applied = def.input_shaper.step(&state.applied, &command, dt);
    state.flap_angle_deg = def
        .flaps
        .step(state.flap_angle_deg, state.applied.flaps, dt);
    (state.applied, math::rad(state.flap_angle_deg))
}

/// Stage 5, engines: RPM, then thrust along the nose at each mount. Returns the mean RPM and, for
/// the propeller model, the torque its engines exert on the airframe (world, N·m): the reaction
/// −Q_engine along the nose and the gyroscopic H × Ω, each where its switch is on
/// ([`crate::propeller`]). With the propeller model each engine's wake goes to `wakes` (one slot
/// per engine, or none when no panel is in the slipstream, [`crate::slipstream`]).
#[allow(clippy::too_many_arguments)]
fn run_engines(
    aircraft: &Aircraft,
    state: &mut State,
    inputs: &Inputs,
    applied: &ControlInputs,
    tick: &Tick,
    air: &Air,
    rho: Real,
    wakes: &mut [Wake],
    out: &mut Output,
) -> (Real, Option<Vec3>) {
    let def = aircraft.def();
    let cmd = EngineCommand {
        throttle: applied.throttle,
        hull_health: inputs.hull_health,
        destroyed: inputs.destroyed,
        failed: inputs.failed_engines,
    };
    let dt = tick.dt;
    let rot = &tick.rotation;
    let nose = -rot.matrix().column(2);
    let (mean_rpm, torque) = match aircraft.propeller() {
        None => {
            let engines = engine::step_engines(
                &def.engine,
                &mut state.engines,
                &cmd,
                dt,
                &mut out.engine_thrust,
            );
            out.thrust = engines.thrust;
            (engines.mean_rpm, None)
        }
        Some(p) => {
            // The air along the shaft: the nose is the body's −Z.
            let shaft = ShaftAir {
                airspeed: -air.body.z,
                density: rho,
            };
            let t = propeller::step_propellers_with_wakes(
                &def.engine,
                p,
                &mut state.engines,
                &cmd,
                &shaft,
                dt,
                &mut out.engine_thrust,
                wakes,
            );
            out.thrust = t.thrust;
            let mut torque = Vec3::zeros();
            if p.reaction_torque {
                torque -= nose * t.engine_torque;
            }
            if p.gyroscopic {
                torque += (nose * t.angular_momentum).cross(&tick.w);
            }
            (t.mean_rpm, Some(torque))
        }
    };
    let engine_slots = out.impulses[aircraft.panels().len() + 1..].iter_mut();
    for ((mount, t), slot) in aircraft
        .engine_mounts()
        .iter()
        .zip(out.engine_thrust.iter())
        .zip(engine_slots)
    {
        *slot = Impulse {
            impulse: nose * (*t * dt),
            point: tick.position + rot * mount,
        };
    }
    (mean_rpm, torque)
}

/// Stage 3, environment: the smoothed AGL and the air density. Returns the smoothed AGL, the raw AGL
/// (m) and the density (kg/m³).
fn environment(
    def: &AircraftDef,
    state: &mut State,
    env_agl: Real,
    tick: &Tick,
    out: &mut Output,
) -> (Real, Real, Real) {
    let pos = tick.position;
    let raw_agl = if env_agl.is_finite() { env_agl } else { pos.y };
    let agl = match state.agl_smoothed {
        None => raw_agl,
        Some(prev) => {
            let a = math::clamp(tick.dt / def.alt_agl_smoothing_tau, 0.0, 1.0);
            prev + a * (raw_agl - prev)
        }
    };
    state.agl_smoothed = Some(agl);
    let rho = def.atmosphere.density(pos.y);
    out.density = rho;
    (agl, raw_agl, rho)
}

/// Stage 4, wind and airspeed: the wind at the aircraft, and airspeed = ground velocity − wind,
/// clamped for the aerodynamics.
fn wind_and_airspeed(
    def: &AircraftDef,
    state: &mut State,
    weather: &mut dyn WeatherSource,
    raw_agl: Real,
    tick: &Tick,
    out: &mut Output,
) -> Air {
    let wind = state.wind.step(
        &def.wind,
        weather,
        tick.position,
        raw_agl,
        state.time,
        tick.dt,
    );
    out.wind = wind;
    let (v_air, clamped) = guards::guard_airspeed(tick.v - wind);
    out.guard.airspeed_clamped = clamped;
    out.airspeed = v_air;
    let q_inv = tick.q.inverse();
    Air {
        world: v_air,
        body: q_inv * v_air,
        speed: v_air.norm(),
        q_inv,
    }
}

/// Stage 6, airflow and surfaces: each panel's airflow (with the slipstream `wash` on the panels in
/// it), its force as an impulse `F·dt` at its world position, and its debug data. Returns the sum
/// of the forces (world, N) and of the Khan & Nahon couples (body, N·m).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn surfaces(
    aircraft: &Aircraft,
    applied: &ControlInputs,
    flap_rad: Real,
    tick: &Tick,
    air: &Air,
    rho: Real,
    wash: Option<(&Slipstream, &[Wake])>,
    out: &mut Output,
) -> (Vec3, Vec3) {
    let def = aircraft.def();
    let aero_on = air.speed > MIN_AERO_AIRSPEED;
    let v_air_body = air.body;
    // With centre-of-mass airflow every panel sees the same air: prepare it once.
    let shared = aero::PanelAirflow::new(v_air_body, rho);
    let per_surface = def.airflow == AirflowMode::PerSurface;
    let w_body = if per_surface {
        air.q_inv * tick.w
    } else {
        Vec3::zeros()
    };
    let frame = TickFrame {
        rotation: tick.q,
        matrix: *tick.rotation.matrix(),
        position: tick.position,
        dt: tick.dt,
    };
    // Every lane starts with the shared airflow (none below MIN_AERO_AIRSPEED); with per-surface
    // airflow each batch fills in its own.
    let mut shared_lanes = LaneFlow::default();
    if aero_on && !per_surface {
        for k in 0..LANES {
            shared_lanes.set(k, &shared);
        }
    }
    // The pitching-moment couples are summed in the body frame and turned to the world once.
    let mut torque_body = Vec3::zeros();
    let mut total = Vec3::zeros();
    let panels = aircraft.panels();
    let n_panels = panels.len();
    let (impulses, surfaces) = (&mut out.impulses[..n_panels], &mut out.surfaces[..n_panels]);
    let batches = panels.chunks(LANES).zip(aircraft.panel_lanes());
    let slots = impulses.chunks_mut(LANES).zip(surfaces.chunks_mut(LANES));
    let deflections = controls::deflections(applied, aircraft.max_deflection(), flap_rad);
    let mut first = 0;
    for ((batch, lanes), (impulses, surfaces)) in batches.zip(slots) {
        let mut deltas = [0.0; LANES];
        for (d, slot) in deltas.iter_mut().zip(lanes.deflection_slot) {
            *d = deflections[usize::from(slot) % controls::DEFLECTION_SLOTS];
        }
        if per_surface
            && aero_on
            && !lanes.per_surface_flows(batch.len(), &v_air_body, &w_body, rho, &mut shared_lanes)
        {
            // A |v + ω × r|² overflowed somewhere: one panel at a time, as the guard does it.
            for k in 0..LANES {
                let f = match batch.get(k) {
                    Some(p) => {
                        let f = guards::guard_airspeed(v_air_body + w_body.cross(&p.arm)).0;
                        aero::PanelAirflow::new(f, rho)
                    }
                    None => aero::PanelAirflow::default(),
                };
                shared_lanes.set(k, &f);
            }
        }
        let end = first + batch.len();
        // The batch's panels in the slipstream (none below MIN_AERO_AIRSPEED).
        let washed = match wash {
            Some((s, wakes)) if aero_on => s.lanes(first / LANES).map(|w| (s, w, wakes)),
            _ => None,
        };
        if let Some((s, w, wakes)) = washed {
            let base = (&v_air_body, per_surface.then_some(&w_body));
            shared_lanes.wash(w, s.panels(), first, lanes, wakes, base, rho);
        }
        let o = lanes.evaluate(batch, &shared_lanes, &deltas, &frame);
        for k in 0..batch.len().min(impulses.len()).min(surfaces.len()) {
            let force = Vec3::new(o.force[0][k], o.force[1][k], o.force[2][k]);
            let point = Vec3::new(o.point[0][k], o.point[1][k], o.point[2][k]);
            total += force;
            torque_body += Vec3::new(o.torque[0][k], o.torque[1][k], o.torque[2][k]);
            impulses[k] = Impulse {
                impulse: Vec3::new(o.impulse[0][k], o.impulse[1][k], o.impulse[2][k]),
                point,
            };
            surfaces[k] = SurfaceDebug {
                alpha_deg: math::deg(o.alpha[k]),
                deflection_deg: math::deg(deltas[k]),
                cl: o.cl[k],
                cd: o.cd[k],
                cm: o.cm[k],
                airspeed: shared_lanes.speed[k],
                force,
                point,
                stalled: o.stalled[k],
            };
        }
        // With centre-of-mass airflow the next batch starts from the shared airflow again.
        if let (false, Some((_, w, _))) = (per_surface, washed) {
            for k in (0..LANES).filter(|k| w.alone[*k] | w.several[*k]) {
                shared_lanes.set(k, &shared);
            }
        }
        first = end;
    }
    (total, torque_body)
}

/// Stage 7, fuselage drag ([`damping::fuselage_drag`]) at the centre of mass; then the tick's total
/// aerodynamic force and couple.
fn fuselage_drag(
    aircraft: &Aircraft,
    tick: &Tick,
    air: &Air,
    rho: Real,
    mut total: Vec3,
    torque_body: Vec3,
    out: &mut Output,
) {
    let def = aircraft.def();
    let dt = tick.dt;
    let com_world = tick.position + tick.rotation * aircraft.center_of_mass();
    let drag = if air.speed > MIN_AERO_AIRSPEED {
        damping::fuselage_drag(air.world, def.fuselage_drag_area, rho)
    } else {
        Vec3::zeros()
    };
    total += drag;
    out.impulses[aircraft.panels().len()] = Impulse {
        impulse: drag * dt,
        point: com_world,
    };
    // Only Khan & Nahon panels make a couple; rotating a zero vector gives zero.
    out.torque_impulse = if torque_body != Vec3::zeros() {
        (tick.q * torque_body) * dt
    } else {
        Vec3::zeros()
    };
    out.aero_force = total;
}

/// Stage 8, angular damping: the multiplier for the angular velocity.
fn angular_damping(def: &AircraftDef, tick: &Tick, airspeed: Real, out: &mut Output) {
    let k = damping::angular_damping_multiplier(def.angular_damping, airspeed, tick.dt);
    out.damping_multiplier = k;
    out.angular_velocity = tick.w * k;
}

/// Stage 9, signals: computed from this tick's state and sanitized.
#[allow(clippy::too_many_arguments)]
fn update_signals(
    aircraft: &Aircraft,
    state: &mut State,
    pos: &Vec3,
    rot: &Mat3,
    v: Vec3,
    v_air_body: Vec3,
    airspeed: Real,
    agl: Real,
    mean_rpm: Real,
    dt: Real,
) {
    let def = aircraft.def();
    // The body axes in the world are the rotation's columns.
    let (right, up) = (rot.column(0), rot.column(1));
    let fwd = -rot.column(2);
    if let (Some(prev), true) = (state.prev_velocity, dt > 0.0) {
        const INV_GRAVITY: Real = 1.0 / GRAVITY;
        let accel = (v - prev) * (1.0 / dt) + Vec3::new(0.0, GRAVITY, 0.0);
        let raw = accel.dot(&up) * INV_GRAVITY;
        state.g_load += G_LOAD_SMOOTHING * (raw - state.g_load);
    }
    state.prev_velocity = Some(v);

    let inv_max_rpm = 1.0 / def.engine.max_rpm;
    let max_def_deg = def.max_control_deflection_deg;
    let a = state.applied;
    // The five angles side by side. asin(u.y) of a unit vector u is atan2(u.y, √(u.x² + u.z²)), and
    // exact near ±90° too; so is the sideslip's asin(v.x/|v|).
    let (vx, vy, vz) = (v_air_body.x, v_air_body.y, v_air_body.z);
    let ys = [fwd.y, -right.y, fwd.x, -vy, vx, 0.0, 0.0, 0.0];
    let xs = [
        math::sqrt(fwd.x * fwd.x + fwd.z * fwd.z),
        up.y,
        -fwd.z,
        -vz,
        math::sqrt(vy * vy + vz * vz),
        1.0,
        1.0,
        1.0,
    ];
    let mut angles = [0.0; 8];
    math::atan2_batch(&ys, &xs, &mut angles);
    let [pitch, bank, heading, aoa, sideslip, ..] = angles.map(math::deg);
    let aero = airspeed > MIN_AERO_AIRSPEED;

    // SafeNum, where it can bite. The guards keep the velocities finite and below 600 m/s and the
    // inputs are clamped, so speeds, control angles, RPM fractions and the atan2 angles are finite
    // and far inside SafeNum's limits by construction; altitude, AGL and gLoad are not (a body at
    // 10¹² m, a huge AGL from the caller, a tiny dt), nor are propeller angles (a huge dt). Debug
    // builds check that the full `sanitize` would change nothing.
    let s = &mut state.signals;
    s.airspeed_kmh = MS_TO_KMH * airspeed;
    s.groundspeed_kmh = MS_TO_KMH * math::sqrt(v.x * v.x + v.z * v.z);
    s.altitude_m = safe_num(pos.y);
    s.altitude_agl_m = safe_num(agl);
    s.climb_rate_ms = v.y;
    s.g_load = safe_num(state.g_load);
    s.rpm = mean_rpm * inv_max_rpm;
    s.main_rotor_rpm_scaled = if mean_rpm > 1.0 {
        0.45 + 0.55 * s.rpm
    } else {
        0.0
    };
    s.elevator_angle_deg = -a.pitch * max_def_deg;
    s.rudder_angle_deg = -a.yaw * max_def_deg;
    s.aileron_angle_deg = a.roll * max_def_deg;
    s.flap_angle_deg = state.flap_angle_deg;
    s.pitch_deg = pitch;
    s.bank_deg = bank;
    s.heading_deg = math::wrap_360(heading);
    s.throttle = a.throttle;
    s.angle_of_attack_deg = if aero { aoa } else { 0.0 };
    s.sideslip_deg = if aero { sideslip } else { 0.0 };
    for ((r, p), e) in s
        .engine_rpm
        .iter_mut()
        .zip(s.propeller_angle_deg.iter_mut())
        .zip(state.engines.iter())
    {
        *r = e.rpm * inv_max_rpm;
        *p = safe_num(e.propeller_angle_deg);
    }
    debug_assert!(
        {
            let mut full = s.clone();
            full.sanitize();
            full == *s
        },
        "a signal needed SafeNum: {s:?}"
    );
}
