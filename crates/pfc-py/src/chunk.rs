//! One world of a `Fleet` and the aircraft it holds, and the layout of the Fleet's arrays.
//!
//! A `Fleet` splits its N aircraft into contiguous chunks (see `fleet_shard.rs` for how many); each
//! chunk steps its own rapier world and writes its rows of the controls, observations and signals
//! arrays. Every aircraft of a chunk has the world id `j` of its row `j` within the chunk.
//!
//! The three arrays are the Fleet's own, but Python holds them too, and can change them in place:
//! `fleet.controls.flags.writeable = False` makes one read-only, `.dtype = np.float16` or `.shape
//! = ...` reinterprets its memory (the read-only `observations` is a view, whose `.base` is the
//! Fleet's buffer). [`Buffers`] borrows the ones a call writes, for the whole call, and checks
//! each is still a writable, C-contiguous float32 array of its shape, so a changed array raises
//! `ArgumentError` naming it before anything moves, instead of a panic or a write past its end.

use numpy::{
    PyArray2, PyArrayDescrMethods, PyArrayMethods, PyReadwriteArray2, PyUntypedArrayMethods,
};
use pfc_core::controls::ControlInputs;
use pfc_core::math::{Real, Vec3};
use pfc_rapier::world::{AircraftId, World};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::arrays;
use crate::error::{Error, Result};
use crate::signals;

/// The observation columns, in order.
pub(crate) const OBSERVATION_COLUMNS: [&str; 13] = [
    "x", "y", "z", "vx", "vy", "vz", "qx", "qy", "qz", "qw", "wx", "wy", "wz",
];
/// Columns of `controls`: the fields of `ControlInputs`, in this order.
pub(crate) const CONTROL_COLUMNS: [&str; 7] = [
    "pitch",
    "roll",
    "yaw",
    "throttle",
    "flaps",
    "brake_left",
    "brake_right",
];
/// Observation columns per aircraft.
pub(crate) const OBS: usize = OBSERVATION_COLUMNS.len();
/// Control columns per aircraft.
pub(crate) const CTRL: usize = CONTROL_COLUMNS.len();
/// Distance between neighbouring aircraft of the starting grid, m: far enough apart that their
/// bounding boxes never overlap, which keeps rapier's broad phase cheap.
pub(crate) const GRID_SPACING_M: Real = 50.0;

/// Where aircraft `i` of `n` starts, relative to the runway threshold: a square grid on the
/// ground, columns along X centred on the runway, rows down the runway (−Z), [`GRID_SPACING_M`]
/// apart.
pub(crate) fn grid_offset(i: usize, n: usize) -> Vec3 {
    let side = (n as f64).sqrt().ceil().max(1.0) as usize;
    let (col, row) = (i % side, i / side);
    Vec3::new(
        (col as Real - (side - 1) as Real / 2.0) * GRID_SPACING_M,
        0.0,
        -(row as Real) * GRID_SPACING_M,
    )
}

/// One chunk's share of a step: the chunk, its rows of controls, observations and signals.
pub(crate) type Work<'a> = (&'a mut Chunk, &'a [f32], &'a mut [f32], &'a mut [f32]);

/// What one parallel pass over the worlds does, in this order: apply the controls (the first pass
/// of a `step`), take `steps` steps, write the observations and signals (the last pass).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pass {
    pub(crate) apply: bool,
    pub(crate) steps: u64,
    pub(crate) write: bool,
}

/// Check that one of the Fleet's arrays is still what the Fleet made: float32, C-contiguous,
/// `rows × cols`. `name` is the attribute Python sees it as.
fn check_layout(name: &str, a: &Bound<'_, PyArray2<f32>>, rows: usize, cols: usize) -> Result<()> {
    let float32 = a.dtype().is_equiv_to(&numpy::dtype::<f32>(a.py()));
    if float32 && a.shape() == [rows, cols] && a.is_c_contiguous() {
        return Ok(());
    }
    Err(Error::argument(
        name,
        format!(
            "the Fleet's {name} array was changed in place (now {} {}{}); it must stay a \
             C-contiguous float32 array of shape ({rows}, {cols})",
            a.dtype(),
            arrays::shape_str(a.shape()),
            if a.is_c_contiguous() {
                ""
            } else {
                ", not contiguous"
            }
        ),
    ))
}

/// Borrow one of the Fleet's arrays to write it, checked (see the module docs).
fn writable<'py>(
    name: &str,
    a: &Bound<'py, PyArray2<f32>>,
    rows: usize,
    cols: usize,
) -> Result<PyReadwriteArray2<'py, f32>> {
    check_layout(name, a, rows, cols)?;
    a.try_readwrite().map_err(|e| {
        Error::argument(
            name,
            format!(
                "the Fleet cannot write its {name} array ({e}): it, or the array it views, was \
                 made read-only (flags.writeable = False); make it writeable again"
            ),
        )
    })
}

/// Copy the Fleet's controls array (`rows × CTRL`, checked) into `out`.
pub(crate) fn read_controls(
    a: &Bound<'_, PyArray2<f32>>,
    rows: usize,
    out: &mut Vec<f32>,
) -> Result<()> {
    check_layout("controls", a, rows, CTRL)?;
    let c = a.try_readonly().map_err(|e| {
        Error::argument(
            "controls",
            format!("the controls array cannot be read: {e}"),
        )
    })?;
    out.clear();
    out.extend_from_slice(c.as_slice().map_err(not_contiguous)?);
    Ok(())
}

/// The Fleet's arrays a call writes, borrowed for the length of the call: the observations and
/// the signals always, the controls for the calls that set them (`step`, `trim`, `reset`,
/// `restore`; `set_state` leaves them alone, so a read-only controls array does not stop it).
pub(crate) struct Buffers<'py> {
    controls: Option<PyReadwriteArray2<'py, f32>>,
    obs: PyReadwriteArray2<'py, f32>,
    sig: PyReadwriteArray2<'py, f32>,
}

impl<'py> Buffers<'py> {
    /// Borrow `controls` (`n × CTRL`, when given), the observations (`n × OBS`) and the signals
    /// (`n × s_cols`); an error names the first that is not as the Fleet made it.
    pub(crate) fn new(
        controls: Option<&Bound<'py, PyArray2<f32>>>,
        obs: &Bound<'py, PyArray2<f32>>,
        sig: &Bound<'py, PyArray2<f32>>,
        n: usize,
        s_cols: usize,
    ) -> Result<Self> {
        Ok(Self {
            controls: controls
                .map(|c| writable("controls", c, n, CTRL))
                .transpose()?,
            obs: writable("observations", obs, n, OBS)?,
            sig: writable("signal_array", sig, n, s_cols)?,
        })
    }

    /// The controls, row by row (borrowed by [`Buffers::new`] when the call writes them).
    pub(crate) fn controls(&mut self) -> Result<&mut [f32]> {
        match &mut self.controls {
            Some(c) => c.as_slice_mut().map_err(not_contiguous),
            None => Err(Error::Internal {
                reason: "the controls array was not borrowed for this call".into(),
            }),
        }
    }

    /// Give the controls back once written, so that other calls can read them meanwhile.
    pub(crate) fn release_controls(&mut self) {
        self.controls = None;
    }

    /// The observations and the signals, row by row.
    pub(crate) fn outputs(&mut self) -> Result<(&mut [f32], &mut [f32])> {
        Ok((
            self.obs.as_slice_mut().map_err(not_contiguous)?,
            self.sig.as_slice_mut().map_err(not_contiguous)?,
        ))
    }
}

/// `Buffers::new` checked the arrays C-contiguous, so this is a bug.
fn not_contiguous(e: numpy::AsSliceError) -> Error {
    Error::Internal {
        reason: e.to_string(),
    }
}

/// One world and the aircraft it holds: fleet indices `first .. first + count`, world ids
/// `0 .. count`.
pub(crate) struct Chunk {
    pub(crate) world: World,
    pub(crate) first: usize,
    pub(crate) count: usize,
}

impl Chunk {
    pub(crate) fn ids(&self) -> impl Iterator<Item = (usize, AircraftId)> + use<> {
        (0..self.count).map(|j| (j, AircraftId(j as u32)))
    }

    /// Do `pass` on this chunk: apply its rows of `controls`, step, write its rows of `obs` and
    /// `sig`.
    pub(crate) fn run(
        &mut self,
        controls: &[f32],
        obs: &mut [f32],
        sig: &mut [f32],
        pass: Pass,
    ) -> Result<()> {
        if pass.apply {
            for (j, id) in self.ids() {
                let row = &controls[j * CTRL..(j + 1) * CTRL];
                self.world.set_controls(id, control_row(row))?;
            }
        }
        for _ in 0..pass.steps {
            self.world.step();
        }
        if pass.write {
            self.write(obs, sig)?;
        }
        Ok(())
    }

    /// Write this chunk's rows of `obs` and `sig`.
    pub(crate) fn write(&self, obs: &mut [f32], sig: &mut [f32]) -> Result<()> {
        let s_cols = sig.len() / self.count.max(1);
        for (j, id) in self.ids() {
            let b = self.world.body_state(id)?;
            let q = arrays::quat_xyzw(&b.orientation);
            let (p, v, w) = (b.position, b.linear_velocity, b.angular_velocity);
            obs[j * OBS..(j + 1) * OBS].copy_from_slice(&[
                p.x, p.y, p.z, v.x, v.y, v.z, q[0], q[1], q[2], q[3], w.x, w.y, w.z,
            ]);
            signals::fill_row(
                self.world.signals(id)?,
                &mut sig[j * s_cols..(j + 1) * s_cols],
            );
        }
        Ok(())
    }
}

/// One `pass` over every chunk, in parallel on `pool` (rayon's global pool when `None`), each
/// with its rows of the `(controls, observations, signals)` arrays (`s_cols` signals a row).
pub(crate) fn run_parallel(
    chunks: &mut [Chunk],
    pool: Option<&rayon::ThreadPool>,
    (controls, obs, sig): (&[f32], &mut [f32], &mut [f32]),
    s_cols: usize,
    pass: Pass,
) -> Result<()> {
    let mut work: Vec<Work<'_>> = Vec::with_capacity(chunks.len());
    let (mut c_rest, mut o_rest, mut s_rest) = (controls, obs, sig);
    for chunk in chunks.iter_mut() {
        let k = chunk.count;
        let (c, cr) = c_rest.split_at(k * CTRL);
        let (o, or) = o_rest.split_at_mut(k * OBS);
        let (s, sr) = s_rest.split_at_mut(k * s_cols);
        (c_rest, o_rest, s_rest) = (cr, or, sr);
        work.push((chunk, c, o, s));
    }
    let job = move || {
        work.into_par_iter()
            .try_for_each(|(chunk, c, o, s)| chunk.run(c, o, s, pass))
    };
    match pool {
        Some(p) => p.install(job),
        None => job(),
    }
}

/// The world and world id of aircraft `i` of a Fleet of `n` split into `chunks`; an
/// `AircraftIndexError` naming `indices` when there is none.
pub(crate) fn locate(chunks: &mut [Chunk], i: usize, n: usize) -> Result<(&mut World, AircraftId)> {
    let c = chunks
        .iter_mut()
        .find(|c| (c.first..c.first + c.count).contains(&i))
        .ok_or(Error::AircraftIndex {
            argument: "indices",
            index: i as i64,
            count: Some(n),
        })?;
    let id = AircraftId((i - c.first) as u32);
    Ok((&mut c.world, id))
}

/// `c` as a row of a Fleet's controls array, in the order of `CONTROL_COLUMNS`.
pub(crate) fn row_of(c: &ControlInputs) -> [f32; CTRL] {
    [
        c.pitch,
        c.roll,
        c.yaw,
        c.throttle,
        c.flaps,
        c.brake_left,
        c.brake_right,
    ]
}

/// One row of a Fleet's controls array, in the order of `CONTROL_COLUMNS`.
pub(crate) fn control_row(row: &[f32]) -> ControlInputs {
    ControlInputs {
        pitch: row[0],
        roll: row[1],
        yaw: row[2],
        throttle: row[3],
        flaps: row[4],
        brake_left: row[5],
        brake_right: row[6],
    }
}

/// Clamp rows of `CONTROL_COLUMNS` (a Fleet's controls array) to the ranges of
/// [`ControlInputs::clamped`], in place: what the core will use. Returns whether any value
/// changed. The values must be finite (the callers check first), so NaN never reaches here.
pub(crate) fn clamp_control_rows(values: &mut [f32]) -> bool {
    // The ranges, read from `ControlInputs::clamped` itself (the lowest and highest value of
    // each column), then one clamp per value with the core's own `math::clamp`: for the finite
    // values that reach here, the bits of `clamped`, in a loop the compiler can keep inline
    // (calling `clamped` row by row cost about 100 instructions per aircraft, callgrind).
    let lo = row_of(&control_row(&[f32::NEG_INFINITY; CTRL]).clamped());
    let hi = row_of(&control_row(&[f32::INFINITY; CTRL]).clamped());
    let mut changed = false;
    for row in values.chunks_exact_mut(CTRL) {
        for (k, v) in row.iter_mut().enumerate() {
            let c = pfc_core::math::clamp(*v, lo[k], hi[k]);
            changed |= c.to_bits() != v.to_bits();
            *v = c;
        }
    }
    changed
}
