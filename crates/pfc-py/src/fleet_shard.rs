//! How a `Fleet` splits its aircraft into rapier worlds, and a Fleet that is one shard of a
//! larger fleet (`Fleet(first_index=, fleet_size=)`, what `pfc.ray.RayFleet` runs on each actor).
//!
//! # Worlds
//!
//! A Fleet of N aircraft on T threads steps `W = max(WORLDS_PER_THREAD · T, ⌈N / 64⌉)` worlds
//! (at most N), an even split in index order: the first `N mod W` worlds hold `⌊N / W⌋ + 1`
//! aircraft, the others `⌊N / W⌋` ([`even_split`]). In flight an aircraft is independent of its
//! world-mates; on the ground rapier's contact solver is not (it solves every contact of a world
//! together), so two runs are bit-identical on the ground only when every aircraft shares its
//! world with the same aircraft.
//!
//! # Shards
//!
//! Aircraft `i` of `Fleet(n, first_index=f, fleet_size=F)` is aircraft `f + i` of a fleet of F:
//! its spawn slot on the grid of F, its gust seed (`seed + f + i`), and so its `reset` and
//! `reset(seed=)`, are those of aircraft `f + i` of `Fleet(F)`. A shard's worlds do not depend on
//! its threads: they are the worlds of the whole fleet's *shard layout* — the even split of F
//! into `⌈F / 64⌉` worlds — that fall in `f .. f + n`, cut at its two ends.
//!
//! So shards are bit-identical to the whole fleet, on the ground too, when
//! - the whole fleet is `Fleet(F, fleet_size=F)` (the shard layout, on any number of threads),
//!   or a plain `Fleet(F)` whose own layout is the same: `WORLDS_PER_THREAD · threads ≤ ⌈F / 64⌉`
//!   (F = 1024: up to 4 threads; F = 4096: up to 16);
//! - and every shard boundary is a world boundary of the shard layout. When F is a multiple of
//!   64 the worlds are the blocks `64 k .. 64 (k + 1)`, so any shard sizes that are multiples of
//!   64 qualify (1024 = 4 × 256, or 256 + 768).
//!
//! Otherwise a world of the whole fleet is cut in two: its aircraft fly bit-identically but roll
//! on the ground with other world-mates, which rapier does not promise to be bit-identical (its
//! SIMD solver, for one, solves several bodies' contacts in one set of lanes). Measured on this
//! build (rapier's scalar solver), it was: cut worlds, and plain Fleets whose worlds hold 1 to 64
//! trainers, rolled and flew bit-identically (tests/python/test_fleet_shard.py pins it).

use crate::error::{Error, Result};
use crate::fleet_args::MAX_FLEET;

/// Worlds per thread: a few chunks per thread let rayon's work stealing even out a core that
/// another process is using, at the cost of one small rapier world each.
pub(crate) const WORLDS_PER_THREAD: usize = 4;

/// Most aircraft in one world. Each world's rapier step has a fixed cost (about as much as three
/// aircraft), and rapier's per-body cost grows a little with the world: counted in instructions
/// (callgrind, 1024 trainers in flight, one thread) a Fleet was cheapest with worlds of 64
/// (32: +12 %; 128, 256 and 1024: +2 to +3 %), and smaller worlds also stay in the caches. That
/// was measured before the worlds flew free of rapier's pipeline while every aircraft is far from
/// the ground (`WorldConfig::free_flight`), which removes the fixed cost in those steps; near the
/// ground it is paid as before.
pub(crate) const MAX_AIRCRAFT_PER_WORLD: usize = 64;

/// The checked `first_index` and `fleet_size` of a Fleet of `n`: `fleet_size` in
/// 1..=[`MAX_FLEET`] (its grid spans 51 km at 2²⁰, where f32 positions are 4 mm apart; a larger
/// grid would fly coarser physics at its edge) and `first_index + n <= fleet_size`; without
/// `fleet_size`, `first_index` must be 0 (the Fleet is the whole fleet).
pub(crate) fn shard_args(
    first_index: i64,
    fleet_size: Option<i64>,
    n: usize,
) -> Result<(usize, Option<usize>)> {
    if first_index < 0 {
        return Err(Error::argument(
            "first_index",
            format!("must be >= 0, got {first_index}"),
        ));
    }
    let Some(size) = fleet_size else {
        if first_index != 0 {
            return Err(Error::argument(
                "first_index",
                format!(
                    "must be 0 without fleet_size (got {first_index}): give fleet_size, the \
                     size of the whole fleet this Fleet is a shard of"
                ),
            ));
        }
        return Ok((0, None));
    };
    if !(1..=MAX_FLEET as i64).contains(&size) {
        return Err(Error::argument(
            "fleet_size",
            format!("must be in 1..={MAX_FLEET} (MAX_FLEET) or None, got {size}"),
        ));
    }
    let (first, size) = (first_index as u64, size as u64);
    if first + n as u64 > size {
        return Err(Error::argument(
            "first_index",
            format!(
                "first_index + n must be <= fleet_size: {first} + {n} = {} > {size}",
                first + n as u64
            ),
        ));
    }
    Ok((first as usize, Some(size as usize)))
}

/// The start of world `k` of `total` aircraft split evenly into `worlds` worlds, in index order
/// (the first `total mod worlds` worlds hold one more); `k = worlds` gives `total`.
pub(crate) fn even_split(total: usize, worlds: usize, k: usize) -> usize {
    let (base, extra) = (total / worlds, total % worlds);
    k * base + k.min(extra)
}

/// The aircraft counts of the worlds of a Fleet of `n` on `threads` threads, in index order,
/// `first_index` and `fleet_size` as [`shard_args`] returns them (see the module docs).
pub(crate) fn world_sizes(
    n: usize,
    threads: usize,
    first_index: usize,
    fleet_size: Option<usize>,
) -> Vec<usize> {
    let Some(size) = fleet_size else {
        let worlds = (WORLDS_PER_THREAD * threads)
            .max(n.div_ceil(MAX_AIRCRAFT_PER_WORLD))
            .clamp(1, n.max(1));
        return (0..worlds)
            .map(|k| even_split(n, worlds, k + 1) - even_split(n, worlds, k))
            .collect();
    };
    let worlds = size.div_ceil(MAX_AIRCRAFT_PER_WORLD).max(1);
    let (lo, hi) = (first_index, first_index + n);
    (0..worlds)
        .filter_map(|k| {
            let a = even_split(size, worlds, k).max(lo);
            let b = even_split(size, worlds, k + 1).min(hi);
            (a < b).then_some(b - a)
        })
        .collect()
}
