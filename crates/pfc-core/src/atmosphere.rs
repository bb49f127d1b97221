//! Air density.
//!
//! Two models:
//!
//! - [`AtmosphereModel::Linear`], the original add-on's: ρ = ρ0 − falloff·h, never below
//!   [`MIN_DENSITY`], and held below [`ISA_FLOOR`] (−1000 m). With the defaults (ρ0 = 1.225 kg/m³, 0.0001 per m) density falls by 0.1 kg/m³
//!   per kilometre and reaches the floor at 11.25 km. Cheap, and within 3 % of the standard
//!   atmosphere below 1 km, but 23 % low at 5 km.
//! - [`AtmosphereModel::Isa`], the International Standard Atmosphere (ICAO Doc 7488): a troposphere
//!   with a lapse rate of 6.5 K/km up to 11 km, then the isothermal lower stratosphere up to 20 km.
//!   Above 20 km the density is held at its 20 km value. Sea level is ρ0 = `air_density_sea_level`.
//!
//! Altitude is the world height of the body origin, m.

use crate::math::{self, Real};

/// Floor of the linear model's density, kg/m³ (docs/model.md §5).
pub const MIN_DENSITY: Real = 0.1;
/// ISA sea-level temperature, K.
pub const ISA_T0: Real = 288.15;
/// ISA troposphere lapse rate, K/m.
pub const ISA_LAPSE: Real = 0.0065;
/// ISA tropopause altitude, m.
pub const ISA_TROPOPAUSE: Real = 11_000.0;
/// Highest altitude the ISA model covers, m; above it the density is held.
pub const ISA_CEILING: Real = 20_000.0;
/// Lowest altitude either model covers (the Dead Sea is −430 m), m; below it the density is held.
/// Without it the linear model's density grows without bound underground (a body teleported to
/// y = −10³⁷ would see ρ ≈ 10³³ kg/m³ and overflow every force).
pub const ISA_FLOOR: Real = -1_000.0;
/// Exponent g0·M/(R·L) − 1 of the troposphere's density law (dimensionless).
const ISA_DENSITY_EXPONENT: Real = 4.255_88;
/// Scale height of the isothermal stratosphere, R·T/(g0·M) at 216.65 K, m.
const ISA_STRATOSPHERE_SCALE_HEIGHT: Real = 6_341.62;

/// Which density law to use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum AtmosphereModel {
    /// ρ0 − falloff·h, floored (the original add-on).
    #[default]
    Linear,
    /// International Standard Atmosphere, troposphere and lower stratosphere.
    Isa,
}

/// The atmosphere tunables.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Atmosphere {
    /// Density law.
    pub model: AtmosphereModel,
    /// Sea-level density ρ0, kg/m³.
    pub air_density_sea_level: Real,
    /// Linear model: density lost per metre of altitude, kg/m³ per m.
    pub density_falloff: Real,
}

impl Default for Atmosphere {
    fn default() -> Self {
        Self {
            model: AtmosphereModel::Linear,
            air_density_sea_level: 1.225,
            density_falloff: 0.0001,
        }
    }
}

impl Atmosphere {
    /// Air density at `altitude` m, kg/m³. A NaN altitude gives the sea-level density.
    ///
    /// ```
    /// use pfc_core::atmosphere::{Atmosphere, AtmosphereModel};
    /// let linear = Atmosphere::default();
    /// assert!((linear.density(1000.0) - 1.125).abs() < 1e-6);
    /// let isa = Atmosphere { model: AtmosphereModel::Isa, ..Default::default() };
    /// assert!((isa.density(5000.0) - 0.7364).abs() < 1e-3);
    /// ```
    pub fn density(&self, altitude: Real) -> Real {
        let h = if altitude.is_nan() {
            0.0
        } else if altitude < ISA_FLOOR {
            ISA_FLOOR
        } else {
            altitude
        };
        match self.model {
            AtmosphereModel::Linear => {
                let rho = self.air_density_sea_level - self.density_falloff * h;
                if rho > MIN_DENSITY { rho } else { MIN_DENSITY }
            }
            AtmosphereModel::Isa => isa_density(self.air_density_sea_level, h),
        }
    }
}

/// ISA density ratio times `rho0` at `altitude` m.
fn isa_density(rho0: Real, altitude: Real) -> Real {
    let h = math::clamp(altitude, ISA_FLOOR, ISA_CEILING);
    let tropo = |h: Real| rho0 * math::powf(1.0 - ISA_LAPSE * h / ISA_T0, ISA_DENSITY_EXPONENT);
    if h <= ISA_TROPOPAUSE {
        tropo(h)
    } else {
        tropo(ISA_TROPOPAUSE) * math::exp(-(h - ISA_TROPOPAUSE) / ISA_STRATOSPHERE_SCALE_HEIGHT)
    }
}
