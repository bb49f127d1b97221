//! `Snapshot.to_bytes` / `Snapshot.from_bytes`: a snapshot as a versioned, checksummed buffer,
//! to write to a file, pickle, or send to another process.
//!
//! The envelope wraps the bytes of each world ([`WorldSnapshot::to_bytes`], pfc-rapier's own
//! versioned, checksummed format) with what the binding keeps beside them. Integers are
//! little-endian, floats their IEEE bits (so a round trip is bit-exact):
//!
//! | offset | size, bytes | field |
//! |---|---|---|
//! | 0 | 8 | [`MAGIC`], `b"PFCPYSN\0"` |
//! | 8 | 4 | envelope version, `u32` ([`VERSION`]) |
//! | 12 | 8 | body length `b`, `u64`: the bytes from offset 20 to the checksum |
//! | 20 | 1 | kind: 1 Sim, 2 Fleet |
//! | 21 | 1 | `ccd`: 0 or 1 |
//! | 22 | 8 | aircraft count `N`, `u64` |
//! | 30 | 4 | `dt`, s, `f32` |
//! | 34 | 8 | fingerprint of the aircraft definitions, `u64` (FNV-1a over their postcard bytes) |
//! | 42 | 8 | seed, `u64` |
//! | 50 | 8 | `first_index`, `u64` (0 for a Sim) |
//! | 58 | 8 | `fleet_size`, `u64` (0: not a shard) |
//! | 66 | 12 | a Fleet's constant wind, 3 × `f32`, m/s (zeros for a Sim) |
//! | 78 | 8 | extra count `m`, `u64` (a Fleet's controls: `7 N`; 0 for a Sim) |
//! | 86 | 4 `m` | the extra values, `f32` each (the controls, row by row) |
//! | 86 + 4 `m` | 8 | world count `W`, `u64` |
//! | … | 8 + `L`ₖ | for each world: its length `L`ₖ, `u64`, then its `WorldSnapshot` bytes |
//! | 20 + `b` | 8 | checksum, `u64`: 64-bit FNV-1a over bytes `0 .. 20 + b` |
//!
//! `from_bytes` checks, in this order, and refuses with a `SnapshotError` saying which: the
//! magic (not a pfc snapshot), the version (found and expected), the length (truncated or
//! oversized: expected and found), the checksum (flipped bits: FNV-1a changes with any change
//! confined to one byte), then the fields (a kind, counts and lengths that fit) and each world's
//! own bytes.
//!
//! **Version rule:** any change to this layout bumps [`VERSION`]; a change inside a world's bytes
//! bumps pfc-rapier's `FORMAT_VERSION`, which that world's check reports. Old bytes are refused,
//! not guessed at.

use pfc_rapier::WorldSnapshot;
use pfc_rapier::snapshot::fnv1a64;

use crate::chunk::CTRL;
use crate::error::{Error, Result};

/// What took a snapshot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    Sim,
    Fleet,
}

impl Kind {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Kind::Sim => "Sim",
            Kind::Fleet => "Fleet",
        }
    }
}

/// The fields a simulation must share with the one a snapshot was taken of to restore it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Owner {
    pub(crate) kind: Kind,
    /// Number of aircraft.
    pub(crate) aircraft: usize,
    /// The fixed step, s.
    pub(crate) dt: f32,
    /// Continuous collision detection on the aircraft.
    pub(crate) ccd: bool,
    /// `snapshot::fingerprint` of the aircraft definitions, in aircraft order.
    pub(crate) fingerprint: u64,
    /// A Fleet's constant wind, m/s, world frame (zero for a Sim, whose wind is not saved).
    pub(crate) wind: [f32; 3],
    /// A Fleet's aircraft 0 is aircraft `first_index` of the whole fleet (0 for a Sim).
    pub(crate) first_index: usize,
    /// The whole fleet's size when the Fleet is a shard (`Fleet(fleet_size=)`), else `None`.
    pub(crate) fleet_size: Option<usize>,
}

/// What a snapshot saves: the worlds, the owner they must be restored into, and what the owner
/// keeps outside them.
pub(crate) struct Saved {
    pub(crate) worlds: Vec<WorldSnapshot>,
    pub(crate) owner: Owner,
    /// The owner's seed (its next `reset` uses it).
    pub(crate) seed: u64,
    /// The owner's state outside the worlds: a Fleet's controls, `[N, 7]` row by row.
    pub(crate) extra: Vec<f32>,
}

/// The first 8 bytes of a `Snapshot.to_bytes` buffer.
pub(crate) const MAGIC: [u8; 8] = *b"PFCPYSN\0";

/// The envelope version `to_bytes` writes and `from_bytes` accepts (bump on any layout change).
pub(crate) const VERSION: u32 = 1;

/// Magic, version and body length, bytes.
const HEADER_LEN: usize = 8 + 4 + 8;

/// The trailing checksum, bytes.
const CHECKSUM_LEN: usize = 8;

fn kind_byte(k: Kind) -> u8 {
    match k {
        Kind::Sim => 1,
        Kind::Fleet => 2,
    }
}

/// The snapshot in the layout of the module docs.
pub(crate) fn encode(s: &Saved) -> Vec<u8> {
    let o = &s.owner;
    let mut out = Vec::with_capacity(HEADER_LEN + 128 + 4 * s.extra.len());
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&0u64.to_le_bytes()); // the body length, filled in below
    out.push(kind_byte(o.kind));
    out.push(u8::from(o.ccd));
    out.extend_from_slice(&(o.aircraft as u64).to_le_bytes());
    out.extend_from_slice(&o.dt.to_bits().to_le_bytes());
    out.extend_from_slice(&o.fingerprint.to_le_bytes());
    out.extend_from_slice(&s.seed.to_le_bytes());
    out.extend_from_slice(&(o.first_index as u64).to_le_bytes());
    out.extend_from_slice(&(o.fleet_size.unwrap_or(0) as u64).to_le_bytes());
    for w in o.wind {
        out.extend_from_slice(&w.to_bits().to_le_bytes());
    }
    out.extend_from_slice(&(s.extra.len() as u64).to_le_bytes());
    for v in &s.extra {
        out.extend_from_slice(&v.to_bits().to_le_bytes());
    }
    out.extend_from_slice(&(s.worlds.len() as u64).to_le_bytes());
    for w in &s.worlds {
        let bytes = w.to_bytes();
        out.extend_from_slice(&(bytes.len() as u64).to_le_bytes());
        out.extend_from_slice(&bytes);
    }
    let body_len = (out.len() - HEADER_LEN) as u64;
    out[HEADER_LEN - 8..HEADER_LEN].copy_from_slice(&body_len.to_le_bytes());
    let checksum = fnv1a64(&out);
    out.extend_from_slice(&checksum.to_le_bytes());
    out
}

fn refuse<T>(reason: String) -> Result<T> {
    Err(Error::Snapshot { reason })
}

/// `b"..."` as Python prints bytes.
fn show_bytes(b: &[u8]) -> String {
    let inner: String = b
        .iter()
        .flat_map(|&c| std::ascii::escape_default(c))
        .map(char::from)
        .collect();
    format!("b\"{inner}\"")
}

/// Reads the fields of a checked body, front to back.
struct Reader<'a> {
    rest: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: u64, what: &str) -> Result<&'a [u8]> {
        if n > self.rest.len() as u64 {
            return refuse(format!(
                "malformed snapshot: {what} needs {n} bytes, {} left",
                self.rest.len()
            ));
        }
        let (head, tail) = self.rest.split_at(n as usize);
        self.rest = tail;
        Ok(head)
    }

    fn u8(&mut self, what: &str) -> Result<u8> {
        Ok(self.take(1, what)?[0])
    }

    fn u32(&mut self, what: &str) -> Result<u32> {
        Ok(u32::from_le_bytes(self.take(4, what)?.try_into().unwrap()))
    }

    fn u64(&mut self, what: &str) -> Result<u64> {
        Ok(u64::from_le_bytes(self.take(8, what)?.try_into().unwrap()))
    }

    fn usize(&mut self, what: &str) -> Result<usize> {
        let v = self.u64(what)?;
        usize::try_from(v).or_else(|_| refuse(format!("malformed snapshot: {what} {v} too large")))
    }

    fn f32(&mut self, what: &str) -> Result<f32> {
        Ok(f32::from_bits(self.u32(what)?))
    }
}

/// Read what [`encode`] wrote, checked as the module docs say.
pub(crate) fn decode(bytes: &[u8]) -> Result<Saved> {
    let found = bytes.len();
    let short = || {
        refuse(format!(
            "truncated snapshot: expected at least {} bytes, found {found}",
            HEADER_LEN + CHECKSUM_LEN
        ))
    };
    let Some(magic) = bytes.get(0..8) else {
        return short();
    };
    if magic != MAGIC {
        return refuse(format!(
            "not a pfc snapshot: it starts {}, expected {}",
            show_bytes(magic),
            show_bytes(&MAGIC)
        ));
    }
    let Some(version) = bytes.get(8..12) else {
        return short();
    };
    let version = u32::from_le_bytes(version.try_into().unwrap());
    if version != VERSION {
        return refuse(format!(
            "snapshot format version {version}, expected version {VERSION} (written by another \
             version of pfc)"
        ));
    }
    let Some(body_len) = bytes.get(12..HEADER_LEN) else {
        return short();
    };
    let body_len = u64::from_le_bytes(body_len.try_into().unwrap());
    let expected = body_len.saturating_add((HEADER_LEN + CHECKSUM_LEN) as u64);
    if found as u64 != expected {
        let what = if (found as u64) < expected {
            "truncated"
        } else {
            "oversized"
        };
        return refuse(format!(
            "{what} snapshot: expected {expected} bytes, found {found}"
        ));
    }
    let (checked, stored) = bytes.split_at(found - CHECKSUM_LEN);
    let stored = u64::from_le_bytes(stored.try_into().unwrap());
    let computed = fnv1a64(checked);
    if stored != computed {
        return refuse(format!(
            "corrupted snapshot (flipped bits): checksum (FNV-1a 64) stored {stored:#018x}, \
             computed {computed:#018x}"
        ));
    }
    let mut r = Reader {
        rest: &checked[HEADER_LEN..],
    };
    let kind = match r.u8("kind")? {
        1 => Kind::Sim,
        2 => Kind::Fleet,
        k => return refuse(format!("malformed snapshot: kind {k}, expected 1 or 2")),
    };
    let ccd = match r.u8("ccd")? {
        0 => false,
        1 => true,
        c => return refuse(format!("malformed snapshot: ccd {c}, expected 0 or 1")),
    };
    let aircraft = r.usize("aircraft count")?;
    let dt = r.f32("dt")?;
    let fingerprint = r.u64("fingerprint")?;
    let seed = r.u64("seed")?;
    let first_index = r.usize("first_index")?;
    let fleet_size = match r.usize("fleet_size")? {
        0 => None,
        s => Some(s),
    };
    let wind = [r.f32("wind")?, r.f32("wind")?, r.f32("wind")?];
    let m = r.u64("extra count")?;
    let raw = r.take(m.saturating_mul(4), "the extra values")?;
    let extra: Vec<f32> = raw
        .chunks_exact(4)
        .map(|b| f32::from_bits(u32::from_le_bytes(b.try_into().unwrap())))
        .collect();
    let expected_extra = match kind {
        Kind::Sim => 0,
        Kind::Fleet => aircraft.saturating_mul(CTRL),
    };
    if extra.len() != expected_extra {
        return refuse(format!(
            "malformed snapshot: {} extra values for a {} of {aircraft} aircraft, expected \
             {expected_extra}",
            extra.len(),
            kind.name()
        ));
    }
    let count = r.u64("world count")?;
    if count == 0 || count > aircraft as u64 {
        return refuse(format!(
            "malformed snapshot: {count} worlds for {aircraft} aircraft"
        ));
    }
    let mut worlds = Vec::with_capacity(count as usize);
    for k in 0..count {
        let len = r.u64("a world's length")?;
        let w = r.take(len, "a world")?;
        worlds.push(
            WorldSnapshot::from_bytes(w)
                .or_else(|e| refuse(format!("world {k} of {count}: {e}")))?,
        );
    }
    if !r.rest.is_empty() {
        return refuse(format!(
            "malformed snapshot: {} bytes after the last world",
            r.rest.len()
        ));
    }
    Ok(Saved {
        worlds,
        owner: Owner {
            kind,
            aircraft,
            dt,
            ccd,
            fingerprint,
            wind,
            first_index,
            fleet_size,
        },
        seed,
        extra,
    })
}
