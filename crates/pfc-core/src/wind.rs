//! Wind: a steady wind from a weather source, a boundary-layer gradient, and gusts.
//!
//! # The model (docs/model.md §6)
//!
//! Aerodynamic forces act on the airspeed, the ground velocity minus the wind. A crosswind therefore
//! makes sideslip and weathervaning, and a headwind separates airspeed from groundspeed.
//!
//! 1. **Steady wind.** A [`WeatherSource`] is read every [`WIND_SAMPLE_INTERVAL`] (0.5 s: at the first
//!    tick, then each time the timer runs out), not every tick. Its vector is multiplied by
//!    `wind_scale`; `wind_scale = 0` means no wind at all.
//! 2. **Gradient.** When the source is read, its vector is multiplied by the boundary-layer factor
//!    `f + (1 − f)·clamp(AGL/H, 0, 1)`, with `f = wind_surface_fraction` and
//!    `H = wind_gradient_height`: half the wind at the ground by default, all of it from 150 m up.
//! 3. **Gusts**, every tick. A gust clock `t` advances by dt, and per axis
//!    `g(t, s) = [sin(0.7t + s) + 0.6·sin(1.7t + 2.3s) + 0.3·sin(3.1t + 5.1s)] / 1.9`, so |g| ≤ 1, with
//!    phase seeds 0 (x), 13.7 (z) and 27.3 (y) plus the aircraft's `gust_seed`. The amplitude is
//!    `gust_intensity · |steady|`, so calm air stays calm; the vertical component is further scaled by
//!    `gust_vertical_scale`.
//!
//! Wind is a vector in the world frame, m/s, pointing where the air moves. A meteorological
//! direction ("wind from 270°") is where it comes from: [`ConstantWind::from_direction`].

use crate::guards::clamp_length;
use crate::math::{self, Real, Vec3};

/// How often the weather source is read, s.
pub const WIND_SAMPLE_INTERVAL: Real = 0.5;
/// Largest steady wind, and largest gust amplitude, the model accepts, m/s. The strongest surface
/// gust ever measured is 113 m/s; a source reporting more than the airspeed clamp (400 m/s) is
/// broken, and an unbounded one would overflow the gusts to infinity.
pub const MAX_WIND_SPEED: Real = 400.0;
/// Largest gust phase offset (`WindState::gust_seed`) used as it is, rad; a larger one, or one that
/// is not finite, counts as 0. The phases 5.1·(27.3 + s) overflow to infinity beyond about
/// 6·10³⁷ rad, and their sines to NaN: a spawn's seed of −∞ turned the wind, the airspeed and every
/// force into NaN (found by the fuzzer, `fuzz/regressions/world_ops/`).
pub const MAX_GUST_SEED: Real = 1.0e30;
/// Gust phase seed of the x axis.
pub const GUST_SEED_X: Real = 0.0;
/// Gust phase seed of the z axis.
pub const GUST_SEED_Z: Real = 13.7;
/// Gust phase seed of the y (vertical) axis.
pub const GUST_SEED_Y: Real = 27.3;

/// Where the steady wind comes from. Implement it for your own weather system.
pub trait WeatherSource {
    /// The wind at world `position` (m) and simulation time `time` (s), m/s, world frame, pointing
    /// where the air moves.
    fn wind(&mut self, position: Vec3, time: Real) -> Vec3;
}

/// The same wind everywhere, always.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ConstantWind(pub Vec3);

impl ConstantWind {
    /// No wind.
    pub fn calm() -> Self {
        Self(Vec3::zeros())
    }

    /// A horizontal wind of `speed` m/s blowing *from* the compass direction `from_deg`
    /// (0 = from −Z "north", 90 = from +X "east").
    ///
    /// ```
    /// use pfc_core::wind::ConstantWind;
    /// // A westerly (from 270°) blows toward +X.
    /// let w = ConstantWind::from_direction(10.0, 270.0).0;
    /// assert!((w.x - 10.0).abs() < 1e-5 && w.z.abs() < 1e-5);
    /// ```
    pub fn from_direction(speed: Real, from_deg: Real) -> Self {
        let a = math::rad(from_deg);
        // Heading h points along (sin h, 0, −cos h); the wind blows the opposite way.
        Self(Vec3::new(-math::sin(a), 0.0, math::cos(a)) * speed)
    }
}

impl WeatherSource for ConstantWind {
    fn wind(&mut self, _position: Vec3, _time: Real) -> Vec3 {
        self.0
    }
}

/// A wind given by a closure `(position m, time s) -> wind m/s`.
#[derive(Clone, Copy, Debug)]
pub struct FnWind<F>(pub F);

impl<F: FnMut(Vec3, Real) -> Vec3> WeatherSource for FnWind<F> {
    fn wind(&mut self, position: Vec3, time: Real) -> Vec3 {
        (self.0)(position, time)
    }
}

impl<W: WeatherSource + ?Sized> WeatherSource for &mut W {
    fn wind(&mut self, position: Vec3, time: Real) -> Vec3 {
        (**self).wind(position, time)
    }
}

/// The wind tunables.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct WindParams {
    /// Multiplier on the weather source's wind (0 = no wind).
    pub wind_scale: Real,
    /// Fraction of the wind felt at the ground.
    pub wind_surface_fraction: Real,
    /// Height above ground where the full wind is reached, m.
    pub wind_gradient_height: Real,
    /// Gust amplitude as a fraction of the steady wind speed.
    pub gust_intensity: Real,
    /// Extra factor on the vertical gust (0..2).
    pub gust_vertical_scale: Real,
}

impl Default for WindParams {
    fn default() -> Self {
        Self {
            wind_scale: 1.0,
            wind_surface_fraction: 0.5,
            wind_gradient_height: 150.0,
            gust_intensity: 0.3,
            gust_vertical_scale: 0.5,
        }
    }
}

impl WindParams {
    /// The boundary-layer factor at `agl` m: f + (1 − f)·clamp(AGL/H, 0, 1).
    pub fn gradient_factor(&self, agl: Real) -> Real {
        let f = self.wind_surface_fraction;
        let h = if agl.is_nan() { 0.0 } else { agl };
        f + (1.0 - f) * math::clamp(h / self.wind_gradient_height, 0.0, 1.0)
    }

    /// The steady wind, m/s (world), that a reading `raw` of the weather source becomes at `agl` m
    /// above ground: scaled by `wind_scale` and the [gradient factor](Self::gradient_factor). A
    /// non-finite reading is calm; an absurd one is limited to [`MAX_WIND_SPEED`] after scaling
    /// (limiting `raw` to MAX/k first keeps `raw·k` from overflowing).
    ///
    /// ```
    /// use pfc_core::math::Vec3;
    /// use pfc_core::wind::WindParams;
    /// let p = WindParams::default(); // half the wind at the ground, all of it from 150 m
    /// assert_eq!(p.steady_wind(Vec3::new(10.0, 0.0, 0.0), 0.0), Vec3::new(5.0, 0.0, 0.0));
    /// assert_eq!(p.steady_wind(Vec3::new(10.0, 0.0, 0.0), 300.0), Vec3::new(10.0, 0.0, 0.0));
    /// ```
    pub fn steady_wind(&self, raw: Vec3, agl: Real) -> Vec3 {
        let k = self.wind_scale * self.gradient_factor(agl);
        if k > 0.0 && math::is_finite_vec(&raw) {
            clamp_length(raw, MAX_WIND_SPEED / k).0 * k
        } else {
            Vec3::zeros()
        }
    }
}

/// One axis of the gust signal, in [−1, 1].
///
/// The sines come from [`math::sin_cos_poly`] (within 8e-8 of libm's up to 8192 rad of phase, about
/// 40 minutes of gust clock at the fastest component; libm's beyond).
#[inline]
pub fn gust_axis(t: Real, seed: Real) -> Real {
    let [a, b, c] = gust_phases(t, seed).map(|x| math::sin_cos_poly(x).0);
    gust_sum(a, b, c)
}

/// The gust signal's angular frequencies, rad/s (docs/model.md §6): 0.7, 1.7 and 3.1.
pub const GUST_FREQUENCIES: [Real; 3] = [0.7, 1.7, 3.1];
/// How far each component's phase moves per radian of seed: 1, 2.3 and 5.1, so that the three
/// components of one axis do not line up.
pub const GUST_SEED_FACTORS: [Real; 3] = [1.0, 2.3, 5.1];
/// The components' amplitudes: 1, 0.6 and 0.3; their sum, 1.9, normalizes the signal to |g| ≤ 1.
pub const GUST_AMPLITUDES: [Real; 3] = [1.0, 0.6, 0.3];
/// 1/1.9, the gust signal's normalization (the sum of [`GUST_AMPLITUDES`]), so that |g| ≤ 1.
const GUST_NORM: Real = 1.0 / 1.9;

/// The three phases of one gust axis at clock `t` s and seed `s` rad: `ωᵢ·t + kᵢ·s`.
#[inline(always)]
fn gust_phases(t: Real, s: Real) -> [Real; 3] {
    let (w, k) = (GUST_FREQUENCIES, GUST_SEED_FACTORS);
    [
        w[0] * t + k[0] * s,
        w[1] * t + k[1] * s,
        w[2] * t + k[2] * s,
    ]
}

/// One gust axis from the sines of its three phases: the amplitude-weighted sum, normalized.
#[inline(always)]
fn gust_sum(a: Real, b: Real, c: Real) -> Real {
    let m = GUST_AMPLITUDES;
    (m[0] * a + m[1] * b + m[2] * c) * GUST_NORM
}

/// The wind state of one aircraft.
///
/// Only [`WindState::step`] advances the sampling timer and the gust clock (read them with the
/// accessors); the gust phase offset is the caller's to choose.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WindState {
    /// The steady wind after scale and gradient, m/s (world).
    steady: Vec3,
    /// Time left until the next read of the weather source, s.
    timer: Real,
    /// Gust clock, s.
    gust_clock: Real,
    /// True once the source has been read.
    sampled: bool,
    /// How many times the source has been read.
    reads: u64,
    /// This aircraft's gust phase offset, rad, added to every axis seed (0 when it is not finite
    /// or beyond ±[`MAX_GUST_SEED`]).
    pub gust_seed: Real,
}

impl WindState {
    /// The steady wind after scale and gradient, m/s (world): the last read of the source.
    pub fn steady(&self) -> Vec3 {
        self.steady
    }

    /// Time left until the next read of the weather source, s.
    pub fn timer(&self) -> Real {
        self.timer
    }

    /// The gust clock, s.
    pub fn gust_clock(&self) -> Real {
        self.gust_clock
    }

    /// True once the source has been read.
    pub fn sampled(&self) -> bool {
        self.sampled
    }

    /// How many times the source has been read.
    pub fn reads(&self) -> u64 {
        self.reads
    }

    /// Take `steady` (m/s, world; scale and gradient applied, [`WindParams::steady_wind`]) as
    /// the steady wind just read from the weather source, as a trimmed start does when it reads
    /// the weather at its place to trim against the air: the next read comes
    /// [`WIND_SAMPLE_INTERVAL`] later, as after any read.
    pub fn set_steady(&mut self, steady: Vec3) {
        self.steady = steady;
        self.timer = WIND_SAMPLE_INTERVAL;
        self.sampled = true;
        self.reads += 1;
    }

    /// Never read the source again: keep the last steady wind (calm if never read). For a copy of
    /// a state that must not touch the weather (the tick module's `refresh_signals`).
    pub(crate) fn freeze_source(&mut self) {
        self.sampled = true;
        self.timer = Real::MAX;
    }

    /// Advance by `dt` and return the wind, m/s (world): steady + gust.
    ///
    /// `time` is the simulation time passed to the source, `position` the body's world position and
    /// `agl` its height above ground (m).
    pub fn step(
        &mut self,
        params: &WindParams,
        source: &mut dyn WeatherSource,
        position: Vec3,
        agl: Real,
        time: Real,
        dt: Real,
    ) -> Vec3 {
        self.timer -= dt;
        if !self.sampled || self.timer <= 0.0 {
            self.steady = params.steady_wind(source.wind(position, time), agl);
            self.timer = WIND_SAMPLE_INTERVAL;
            self.sampled = true;
            self.reads += 1;
        }
        self.gust_clock += dt;
        self.steady + gust(params, self.steady.norm(), self.gust_clock, self.gust_seed)
    }
}

/// The gust vector, m/s, for a steady wind of `steady_speed` m/s at gust clock `t` s, with the
/// aircraft's phase offset `seed` rad (0 when it is not finite or beyond ±[`MAX_GUST_SEED`]).
///
/// The same numbers as three [`gust_axis`] calls, with the nine sines evaluated side by side.
pub fn gust(params: &WindParams, steady_speed: Real, t: Real, seed: Real) -> Vec3 {
    let seed = if math::abs(seed) <= MAX_GUST_SEED {
        seed
    } else {
        0.0
    };
    let amp = params.gust_intensity * steady_speed;
    let amp = if amp < MAX_WIND_SPEED {
        amp
    } else {
        MAX_WIND_SPEED
    };
    if amp == 0.0 {
        return Vec3::zeros();
    }
    let seeds = [GUST_SEED_X + seed, GUST_SEED_Y + seed, GUST_SEED_Z + seed];
    // Nine phases, padded to twelve: three rows of four.
    let mut phases = [0.0; 12];
    for (p, s) in phases.chunks_exact_mut(3).zip(seeds) {
        p.copy_from_slice(&gust_phases(t, s));
    }
    let mut sines = [0.0; 12];
    math::sin_batch(&phases, &mut sines);
    let axis = |k: usize| gust_sum(sines[k], sines[k + 1], sines[k + 2]);
    Vec3::new(
        amp * axis(0),
        amp * params.gust_vertical_scale * axis(3),
        amp * axis(6),
    )
}
