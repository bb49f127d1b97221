//! [`Replica`]: an aircraft's instruments on a peer that does not simulate it.
//!
//! Only the authoritative simulation computes wind and forces. It encodes each aircraft's signals
//! with [`pfc_core::signals::Signals::encode`] ([`crate::World::encode_signals`]) and sends the
//! bytes; a replica decodes them ([`Replica::receive`]) so that every peer can show the gauges, and
//! advances the propeller angles itself from the `EngineRPM_n` signals ([`Replica::advance`]).
//! Each decoded value is within its signal's `resolution()` of the authority's: exact for the raw
//! (`None`) signals, 1/131070 for `Range01`, 0.0027° for `RotDeg`.
//!
//! ```
//! use pfc_rapier::{Replica, presets};
//! use pfc_core::signals::Signals;
//! let trainer = presets::trainer();
//! let mut authority = Signals::new(1);
//! authority.airspeed_kmh = 180.0;
//! authority.engine_rpm[0] = 0.9;
//! let mut wire = Vec::new();
//! authority.encode(&mut wire);
//! let mut replica = Replica::new(&trainer);
//! replica.receive(&wire)?;
//! replica.advance(1.0 / 60.0);
//! assert_eq!(replica.signals().airspeed_kmh, 180.0);
//! assert!(replica.signals().propeller_angle_deg[0] > 0.0);
//! # Ok::<(), pfc_rapier::Error>(())
//! ```

use pfc_core::aircraft::Aircraft;
use pfc_core::math::Real;
use pfc_core::signals::Signals;

use crate::error::Error;

/// The replicated signals of one aircraft.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Replica {
    signals: Signals,
    max_rpm: Real,
}

impl Replica {
    /// A replica of `aircraft`, all signals zero until the first [`Replica::receive`].
    pub fn new(aircraft: &Aircraft) -> Self {
        Self {
            signals: Signals::new(aircraft.engine_count()),
            max_rpm: aircraft.def().engine.max_rpm,
        }
    }

    /// Take an encoded snapshot from the authority. The propeller angles are kept (they are local).
    pub fn receive(&mut self, bytes: &[u8]) -> Result<(), Error> {
        let mut s = Signals::decode(bytes)?;
        if s.propeller_angle_deg.len() == self.signals.propeller_angle_deg.len() {
            s.propeller_angle_deg
                .clone_from(&self.signals.propeller_angle_deg);
        }
        self.signals = s;
        Ok(())
    }

    /// Advance the propeller angles by `dt` seconds at the last received RPM.
    pub fn advance(&mut self, dt: Real) {
        self.signals.advance_propellers(self.max_rpm, dt);
    }

    /// The signals as last received, with locally advanced propeller angles.
    pub fn signals(&self) -> &Signals {
        &self.signals
    }
}
