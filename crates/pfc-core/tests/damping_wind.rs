//! Angular damping, fuselage drag (docs/model.md §5) and wind and gusts (§6).

mod common;

use common::{assert_close, assert_vec_close, level_body, light_aircraft};
use pfc_core::damping::{angular_damping_multiplier, fuselage_drag, speed_factor};
use pfc_core::math::{Real, Vec3};
use pfc_core::model::{BodyState, Environment, Inputs, Output, State, step};
use pfc_core::wind::{ConstantWind, WeatherSource, WindParams, WindState, gust, gust_axis};

#[test]
fn damping_speed_factor_clamps_at_0_1_and_1_5() {
    let dt = 1.0 / 60.0;
    for (speed, factor) in [
        (0.0, 0.1),
        (8.0, 0.1),
        (40.0, 0.5),
        (80.0, 1.0),
        (120.0, 1.5),
        (200.0, 1.5),
    ] {
        assert_close(
            speed_factor(speed),
            factor,
            1e-6,
            &format!("factor at {speed} m/s"),
        );
        let m = angular_damping_multiplier(2.0, speed, dt);
        assert_close(
            m,
            1.0 - 2.0 * factor * dt,
            1e-6,
            &format!("multiplier at {speed} m/s"),
        );
    }
    assert_eq!(
        speed_factor(Real::NAN),
        0.1,
        "NaN airspeed counts as standing still"
    );
}

#[test]
fn damping_saturates_at_large_dt() {
    // k·factor·dt ≥ 1 stops the rotation, it never reverses it.
    assert_eq!(angular_damping_multiplier(2.0, 80.0, 1.0), 0.0);
    assert_eq!(
        angular_damping_multiplier(2.0, 120.0, 0.4),
        0.0,
        "2·1.5·0.4 = 1.2"
    );
    assert_eq!(angular_damping_multiplier(2.0, 80.0, 10.0), 0.0);
    assert_close(
        angular_damping_multiplier(2.0, 80.0, 0.4),
        0.2,
        1e-6,
        "just below",
    );
    assert_eq!(
        angular_damping_multiplier(0.0, 80.0, 0.4),
        1.0,
        "no damping"
    );
}

#[test]
fn damping_applied_to_the_angular_velocity_in_the_tick() {
    let a = light_aircraft();
    let mut body = level_body(40.0, 0.0);
    body.angular_velocity = Vec3::new(0.5, -0.2, 1.0);
    let (_, out) = common::calm_tick(&a, &body, &Inputs::default(), 0.05);
    // 40 m/s: factor 0.5, 1 − 2·0.5·0.05 = 0.95.
    assert_close(out.damping_multiplier, 0.95, 1e-6, "multiplier");
    assert_vec_close(
        out.angular_velocity,
        body.angular_velocity * 0.95,
        1e-6,
        "ω",
    );
}

#[test]
fn fuselage_drag_is_half_rho_v_squared_cda() {
    let f = fuselage_drag(Vec3::new(0.0, 0.0, -50.0), 0.6, 1.225);
    // ½·1.225·50²·0.6 = 918.75 N, against the motion.
    assert_vec_close(f, Vec3::new(0.0, 0.0, 918.75), 1e-3, "fuselage drag");
    let v = Vec3::new(30.0, -40.0, 0.0);
    let f = fuselage_drag(v, 1.0, 1.0);
    assert_close(f.norm(), 0.5 * 2500.0, 1e-2, "|F| at 50 m/s");
    assert_close(
        f.normalize().dot(&v.normalize()),
        -1.0,
        1e-6,
        "antiparallel",
    );
}

#[test]
fn gradient_factor_defaults() {
    let w = WindParams::default();
    for (agl, factor) in [
        (0.0, 0.5),
        (75.0, 0.75),
        (150.0, 1.0),
        (300.0, 1.0),
        (-20.0, 0.5),
    ] {
        assert_close(
            w.gradient_factor(agl),
            factor,
            1e-6,
            &format!("factor at {agl} m"),
        );
    }
}

#[test]
fn from_direction_is_where_the_wind_comes_from() {
    assert_vec_close(
        ConstantWind::from_direction(10.0, 270.0).0,
        Vec3::new(10.0, 0.0, 0.0),
        1e-5,
        "from 270° blows toward +X",
    );
    assert_vec_close(
        ConstantWind::from_direction(4.0, 0.0).0,
        Vec3::new(0.0, 0.0, 4.0),
        1e-5,
        "from north (−Z) blows toward +Z",
    );
    assert_vec_close(
        ConstantWind::from_direction(4.0, 90.0).0,
        Vec3::new(-4.0, 0.0, 0.0),
        1e-5,
        "from east (+X) blows toward −X",
    );
}

#[test]
fn gusts_bounded_by_their_amplitude() {
    let p = WindParams::default();
    let steady = 10.0;
    let amp = p.gust_intensity * steady; // 3 m/s
    let mut peak = Vec3::zeros();
    for i in 0..200_000 {
        let t = i as Real * 0.05;
        let g = gust(&p, steady, t, 0.0);
        for k in 0..3 {
            peak[k] = peak[k].max(g[k].abs());
        }
    }
    assert!(
        peak.x <= amp && peak.z <= amp,
        "horizontal peak {peak:?} > {amp}"
    );
    assert!(
        peak.y <= amp * 0.5,
        "vertical peak {} > {}",
        peak.y,
        amp * 0.5
    );
    // Not vacuous: the three sines (frequencies 7:17:31, period 20π s) line up well enough to
    // reach 0.73 (x), 0.99 (y) and 0.93 (z) of the bound.
    assert!(peak.x > 0.7 * amp && peak.z > 0.9 * amp, "peak {peak:?}");
    assert!(peak.y > 0.95 * amp * 0.5, "vertical peak {}", peak.y);
    // The formula by hand at t = 1, seed 0: [sin 0.7 + 0.6·sin 1.7 + 0.3·sin 3.1]/1.9.
    let hand = (0.7f32.sin() + 0.6 * 1.7f32.sin() + 0.3 * 3.1f32.sin()) / 1.9;
    assert_close(gust_axis(1.0, 0.0), hand, 1e-6, "g(1, 0)");
    assert_close(
        gust(&p, steady, 1.0, 0.0).x,
        amp * hand,
        1e-5,
        "x gust at t = 1",
    );
}

#[test]
fn calm_air_stays_calm() {
    let p = WindParams::default();
    for i in 0..1000 {
        assert_eq!(gust(&p, 0.0, i as Real * 0.37, 1.3), Vec3::zeros());
    }
    let mut calm = ConstantWind::calm();
    let mut w = WindState::default();
    for _ in 0..500 {
        let v = w.step(&p, &mut calm, Vec3::zeros(), 500.0, 0.0, 1.0 / 60.0);
        assert_eq!(v, Vec3::zeros());
    }
}

/// A weather source that counts its reads.
struct Counting {
    reads: u32,
    wind: Vec3,
}

impl WeatherSource for Counting {
    fn wind(&mut self, _position: Vec3, _time: Real) -> Vec3 {
        self.reads += 1;
        self.wind
    }
}

#[test]
fn weather_source_read_at_2_hz() {
    let a = light_aircraft();
    let mut state = State::new(&a);
    let mut out = Output::new(&a);
    let mut src = Counting {
        reads: 0,
        wind: Vec3::new(5.0, 0.0, 0.0),
    };
    let dt = 1.0 / 120.0;
    let body = level_body(50.0, 0.0);
    for tick in 0..1200 {
        let mut env = Environment {
            weather: &mut src,
            agl: 1000.0,
        };
        step(
            &a,
            &mut state,
            &body,
            &Inputs::default(),
            &mut env,
            dt,
            &mut out,
        );
        if tick == 0 {
            assert_eq!(state.wind.reads(), 1, "read at the first tick");
        }
    }
    assert!(
        (20..=21).contains(&src.reads),
        "{} reads in 10 s",
        src.reads
    );
    assert_eq!(state.wind.reads(), src.reads as u64);
}

#[test]
fn gradient_applied_when_the_source_is_read() {
    let p = WindParams {
        gust_intensity: 0.0,
        ..Default::default()
    };
    let mut src = ConstantWind(Vec3::new(0.0, 0.0, 8.0));
    let mut w = WindState::default();
    let v = w.step(&p, &mut src, Vec3::zeros(), 75.0, 0.0, 0.01);
    assert_vec_close(
        v,
        Vec3::new(0.0, 0.0, 6.0),
        1e-6,
        "75 m AGL: 0.75 of the wind",
    );
    // Between reads the steady wind holds, whatever the AGL does.
    let v = w.step(&p, &mut src, Vec3::zeros(), 0.0, 0.01, 0.01);
    assert_vec_close(
        v,
        Vec3::new(0.0, 0.0, 6.0),
        1e-6,
        "held until the next read",
    );
}

fn wind_after(params: WindParams, seed: Real, ticks: u32) -> Vec<Vec3> {
    let mut def = common::light_aircraft_def();
    def.wind = params;
    let a = def.validate().unwrap();
    let mut state = State::with_gust_seed(&a, seed);
    let mut out = Output::new(&a);
    let mut src = ConstantWind(Vec3::new(0.0, 0.0, 20.0));
    let body = BodyState {
        position: Vec3::new(0.0, 400.0, 0.0),
        linear_velocity: Vec3::new(0.0, 0.0, -50.0),
        ..Default::default()
    };
    let mut winds = Vec::new();
    for _ in 0..ticks {
        let mut env = Environment {
            weather: &mut src,
            agl: 400.0,
        };
        step(
            &a,
            &mut state,
            &body,
            &Inputs::default(),
            &mut env,
            0.02,
            &mut out,
        );
        winds.push(out.wind);
    }
    winds
}

#[test]
fn wind_scale_zero_means_no_wind_at_all() {
    let none = WindParams {
        wind_scale: 0.0,
        ..Default::default()
    };
    for w in wind_after(none, 0.0, 200) {
        assert_eq!(w, Vec3::zeros());
    }
    // With the default scale the 20 m/s source blows, and gusts move it.
    let winds = wind_after(WindParams::default(), 0.0, 200);
    assert!(
        winds.iter().all(|w| (w.z - 20.0).abs() <= 6.0 + 1e-4),
        "within ±0.3·20"
    );
    assert!(
        winds.iter().any(|w| (w.z - 20.0).abs() > 0.5),
        "gusts are active"
    );
}

#[test]
fn different_gust_seeds_give_different_gusts() {
    let a = wind_after(WindParams::default(), 0.0, 50);
    let b = wind_after(WindParams::default(), 1.0, 50);
    let same = wind_after(WindParams::default(), 0.0, 50);
    assert_eq!(a, same, "the gusts are deterministic");
    let largest = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, Real::max);
    assert!(
        largest > 1.0,
        "seeds 0 and 1 differ by at most {largest} m/s"
    );
}

/// A spawn's gust seed of −∞ turned every phase, the wind, the airspeed and the forces into NaN
/// (found by the fuzzer, fuzz/regressions/world_ops/). A seed that is not finite, or beyond
/// ±MAX_GUST_SEED (where 5.1·(27.3 + s) overflows), gusts as seed 0 does, to the bit.
#[test]
fn a_broken_gust_seed_counts_as_zero() {
    use pfc_core::wind::MAX_GUST_SEED;
    assert_eq!(MAX_GUST_SEED, 1.0e30);
    let zero = wind_after(WindParams::default(), 0.0, 50);
    for seed in [Real::NEG_INFINITY, Real::NAN, Real::MAX, -1.0e31] {
        assert_eq!(
            wind_after(WindParams::default(), seed, 50),
            zero,
            "seed {seed}"
        );
    }
    // The limit itself is a seed like any other: finite gusts, not those of seed 0.
    let at_limit = wind_after(WindParams::default(), MAX_GUST_SEED, 50);
    assert!(at_limit.iter().all(|w| w.iter().all(|c| c.is_finite())));
    assert_ne!(at_limit, zero);
}

#[test]
fn absurd_weather_source_is_limited_not_overflowed() {
    // Found by proptest_tick: a source reporting 10³⁰ m/s made the gust amplitude infinite and the
    // airspeed NaN. The steady wind is now limited to MAX_WIND_SPEED after scale and gradient.
    use pfc_core::wind::MAX_WIND_SPEED;
    let p = WindParams {
        gust_intensity: 0.0,
        ..Default::default()
    };
    let mut src = ConstantWind(Vec3::new(1.0e30, 0.0, 1.0e30));
    let mut w = WindState::default();
    let v = w.step(&p, &mut src, Vec3::zeros(), 500.0, 0.0, 0.01);
    assert_close(v.norm(), MAX_WIND_SPEED, 1e-2, "|wind|");
    assert_close(v.x, v.z, 1e-3, "direction kept");
    // Gusts on top stay finite and bounded by the amplitude limit too.
    let mut w = WindState::default();
    let huge = WindParams {
        gust_intensity: 1.0e30,
        ..Default::default()
    };
    let v = w.step(&huge, &mut src, Vec3::zeros(), 500.0, 0.0, 0.01);
    assert!(v.iter().all(|c| c.is_finite()), "{v:?}");
    assert!(v.norm() <= 2.0 * MAX_WIND_SPEED * 1.001, "{v:?}");
    // An ordinary wind is untouched by the limit: 12 m/s at 75 m AGL is 0.75·12 exactly.
    let mut src = ConstantWind(Vec3::new(12.0, 0.0, 0.0));
    let mut w = WindState::default();
    assert_eq!(
        w.step(&p, &mut src, Vec3::zeros(), 75.0, 0.0, 0.01),
        Vec3::new(9.0, 0.0, 0.0)
    );
}

#[test]
fn underground_density_is_held_at_the_floor() {
    // Found by proptest_tick: at y = −1.7·10³⁷ m the linear model gave ρ ≈ 10³³ kg/m³.
    use pfc_core::atmosphere::{Atmosphere, AtmosphereModel};
    let linear = Atmosphere::default();
    assert_close(linear.density(-1000.0), 1.325, 1e-6, "ρ(−1000 m)");
    assert_eq!(linear.density(-1.7e37), linear.density(-1000.0));
    assert_close(
        linear.density(-400.0),
        1.265,
        1e-6,
        "ρ(−400 m), above the floor",
    );
    assert_close(linear.density(1000.0), 1.125, 1e-6, "ρ(1000 m)");
    assert_close(linear.density(20_000.0), 0.1, 1e-7, "the 0.1 kg/m³ floor");
    let isa = Atmosphere {
        model: AtmosphereModel::Isa,
        ..Default::default()
    };
    assert_close(isa.density(0.0), 1.225, 1e-6, "ISA sea level");
    assert_close(isa.density(11_000.0), 0.3639, 1e-3, "ISA tropopause");
    assert_eq!(isa.density(-1.0e30), isa.density(-1000.0));
}
