//! A `no_std` staticlib that links pfc-core and runs it: the proof that the core needs neither std
//! nor unwinding. Built by `scripts/check-nostd.sh`; not a library anyone should use.
//!
//! pfc-core allocates (its panels and buffers are `Vec`s), so a freestanding binary needs a global
//! allocator; [`Bump`] is the smallest one that works: a bump pointer over a static buffer that
//! never frees.

#![no_std]

extern crate alloc;

use core::alloc::{GlobalAlloc, Layout};
use core::cell::UnsafeCell;
use core::sync::atomic::{AtomicUsize, Ordering};

use alloc::string::String;
use alloc::vec;
use pfc_core::aircraft::{AircraftDef, SurfaceDef};
use pfc_core::controls::{ControlAxis, ControlInputs};
use pfc_core::math::{Real, Vec3};
use pfc_core::model::{BodyState, Environment, Inputs, Output, State, step};
use pfc_core::signals::Signals;
use pfc_core::wind::ConstantWind;

/// Size of the heap, bytes. One probe allocates a few kilobytes.
const HEAP_SIZE: usize = 256 * 1024;

/// A bump allocator over a static buffer: `alloc` moves a pointer forward, `dealloc` does nothing.
struct Bump {
    heap: UnsafeCell<[u8; HEAP_SIZE]>,
    next: AtomicUsize,
}

// SAFETY: the buffer is only handed out in disjoint pieces, reserved through the atomic `next`.
unsafe impl Sync for Bump {}

unsafe impl GlobalAlloc for Bump {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let base = self.heap.get() as usize;
        let mut start = 0;
        let reserved = self
            .next
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |next| {
                start = (base + next).next_multiple_of(layout.align()) - base;
                let end = start.checked_add(layout.size())?;
                (end <= HEAP_SIZE).then_some(end)
            });
        match reserved {
            // SAFETY: `start + size <= HEAP_SIZE`, so the piece lies inside the buffer.
            Ok(_) => unsafe { (self.heap.get() as *mut u8).add(start) },
            Err(_) => core::ptr::null_mut(),
        }
    }

    unsafe fn dealloc(&self, _ptr: *mut u8, _layout: Layout) {}
}

#[global_allocator]
static ALLOCATOR: Bump = Bump {
    heap: UnsafeCell::new([0; HEAP_SIZE]),
    next: AtomicUsize::new(0),
};

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

/// Validate a small aircraft (wing, elevator, fin), fly one tick at 50 m/s in air of density
/// `rho` kg/m³ with a 5 m/s wind, encode its signals, and return the lift (N, world +Y) of the
/// aerodynamic forces; NaN when the definition is rejected.
#[unsafe(no_mangle)]
pub extern "C" fn pfc_nostd_probe(rho: Real) -> Real {
    let mut def = AircraftDef {
        name: String::from("probe"),
        surfaces: vec![
            SurfaceDef {
                position: [2.5, 0.0, 0.0],
                chord: 1.5,
                span: 5.0,
                ..Default::default()
            },
            SurfaceDef {
                position: [0.9, 0.0, 4.5],
                chord: 1.0,
                span: 1.8,
                flap_fraction: 0.4,
                control_axis: ControlAxis::Elevator,
                lift_model: pfc_core::aero::LiftModel::KhanNahon,
                ..Default::default()
            },
            SurfaceDef {
                position: [0.0, 0.8, 4.6],
                rotation_deg: [0.0, 0.0, -90.0],
                mirror: false,
                chord: 1.2,
                span: 1.4,
                control_axis: ControlAxis::Rudder,
                ..Default::default()
            },
        ],
        ..Default::default()
    };
    def.atmosphere.air_density_sea_level = rho;
    let Ok(aircraft) = def.validate() else {
        return Real::NAN;
    };
    let mut state = State::new(&aircraft);
    let mut out = Output::new(&aircraft);
    let body = BodyState {
        position: Vec3::new(0.0, 0.0, 0.0),
        linear_velocity: Vec3::new(0.0, -3.0, -50.0),
        ..Default::default()
    };
    let inputs = Inputs {
        controls: ControlInputs {
            pitch: 0.2,
            throttle: 0.8,
            ..Default::default()
        },
        ..Default::default()
    };
    let mut wind = ConstantWind::from_direction(5.0, 270.0);
    let mut env = Environment {
        weather: &mut wind,
        agl: 300.0,
    };
    step(&aircraft, &mut state, &body, &inputs, &mut env, 1.0 / 120.0, &mut out);
    let mut wire = alloc::vec::Vec::new();
    state.signals.encode(&mut wire);
    match Signals::decode(&wire) {
        Ok(s) if s.airspeed_kmh > 0.0 => out.aero_force.y,
        _ => Real::NAN,
    }
}
