//! Print the trainer's (or any preset's) trim across airspeeds: `cargo run -p pfc-rapier --example
//! trim_table -- [preset]`.
use pfc_rapier::{presets, trim};

fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "trainer".into());
    let aircraft = presets::load(&name).expect("preset");
    println!("{name}: airspeed, alpha, pitch input, elevator, throttle, thrust, L/D");
    for v in (20..=65).step_by(3) {
        match trim::level(&aircraft, v as f32, 500.0) {
            Ok(t) => println!(
                "{v:>3} m/s  alpha {:6.2}°  pitch {:6.3}  elev {:6.2}°  throttle {:5.3}  thrust {:6.0} N  L/D {:5.2}  (res {:.3} N, {:.3} N·m, {} it)",
                t.alpha_deg,
                t.pitch_input,
                t.elevator_deg,
                t.throttle,
                t.thrust_n,
                t.lift_to_drag(),
                t.residual_force_n,
                t.residual_moment_nm,
                t.iterations
            ),
            Err(e) => println!("{v:>3} m/s  {e}"),
        }
    }
}
