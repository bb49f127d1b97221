//! [`World::digest`]: a 64-bit hash of a run, bit for bit.

use pfc_core::math::Real;

use super::state::World;

impl World {
    /// A hash of every aircraft's body state and signals, bit for bit: equal digests mean equal
    /// runs (FNV-1a, 64 bits).
    pub fn digest(&self) -> u64 {
        let mut h = Fnv::default();
        h.u64(self.steps);
        for s in self.slots.iter().flatten() {
            if let Some(b) = self.bodies.get(s.flight.handle()) {
                let p = b.position();
                for x in [
                    p.translation.x,
                    p.translation.y,
                    p.translation.z,
                    p.rotation.x,
                    p.rotation.y,
                    p.rotation.z,
                    p.rotation.w,
                ] {
                    h.f32(x);
                }
                for v in [b.linvel(), b.angvel()] {
                    h.f32(v.x);
                    h.f32(v.y);
                    h.f32(v.z);
                }
            }
            let sig = match &s.replica {
                Some(r) => r.signals(),
                None => s.flight.signals(),
            };
            for v in sig.values() {
                h.f32(v);
            }
            for e in &s.flight.state().engines {
                h.f32(e.rpm);
            }
        }
        h.0
    }
}

/// FNV-1a over the bits of floats.
struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    fn u64(&mut self, x: u64) {
        for b in x.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn f32(&mut self, x: Real) {
        self.u64(u64::from(x.to_bits()));
    }
}
