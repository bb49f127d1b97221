//! The core alone, with no physics engine: a scripted throttle and elevator input on a small
//! aircraft held at a fixed attitude in a 5 m/s westerly, printing forces and signals twice per
//! second. Run with `cargo run --example core_tick`.

use pfc::math::Vec3;
use pfc::prelude::*;

fn main() -> Result<(), DefinitionError> {
    let mut def = AircraftDef {
        name: "core-demo".into(),
        mass: 1043.0,
        ..Default::default()
    };
    def.surfaces.push(SurfaceDef {
        name: "wing".into(),
        position: [2.75, 0.0, 0.0],
        chord: 1.5,
        span: 5.4,
        ..Default::default()
    });
    def.surfaces.push(SurfaceDef {
        name: "elevator".into(),
        position: [0.9, 0.0, 4.6],
        chord: 1.0,
        span: 1.8,
        control_axis: ControlAxis::Elevator,
        flap_fraction: 0.4,
        ..Default::default()
    });
    let aircraft = def.validate()?;
    let mut state = State::new(&aircraft);
    let mut out = Output::new(&aircraft);
    let mut wind = ConstantWind::from_direction(5.0, 270.0);
    let dt = 1.0 / 120.0;
    let body = BodyState {
        position: Vec3::new(0.0, 1000.0, 0.0),
        linear_velocity: Vec3::new(0.0, 0.0, -50.0),
        ..Default::default()
    };
    println!(
        "{:>5} {:>8} {:>6} {:>8} {:>9} {:>9} {:>8} {:>7}",
        "t s", "throttle", "pitch", "RPM", "thrust N", "lift N", "IAS km/h", "AoA deg"
    );
    for tick in 0..=(6 * 120) {
        let t = tick as f32 * dt;
        let controls = ControlInputs {
            throttle: if t < 1.0 { 0.0 } else { 1.0 },
            pitch: if t > 4.0 { 0.5 } else { 0.0 },
            ..Default::default()
        };
        let inputs = Inputs {
            controls,
            ..Default::default()
        };
        let mut env = Environment {
            weather: &mut wind,
            agl: body.position.y,
        };
        step(
            &aircraft, &mut state, &body, &inputs, &mut env, dt, &mut out,
        );
        if tick % 60 == 0 {
            let s = &state.signals;
            println!(
                "{:>5.1} {:>8.2} {:>6.2} {:>8.0} {:>9.1} {:>9.1} {:>8.1} {:>7.2}",
                t,
                controls.throttle,
                controls.pitch,
                s.rpm * aircraft.def().engine.max_rpm,
                out.thrust,
                out.aero_force.y,
                s.airspeed_kmh,
                s.angle_of_attack_deg
            );
        }
    }
    Ok(())
}
