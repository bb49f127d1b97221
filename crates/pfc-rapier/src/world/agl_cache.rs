//! AGL without a ray every tick: where the ground below an aircraft is the flat top of a box, the
//! world remembers that box and an obstacle-free square around the aircraft, and computes the
//! height above it instead of casting the ray again ([`AglCache`]).
//!
//! # The rule
//!
//! When the world casts an aircraft's AGL ray ([`cast_and_certify`]), it also looks at what the
//! ray hit. The cache is written when:
//!
//! - the scene is small (at most [`AGL_BRUTE_FORCE_MAX_COLLIDERS`] colliders) and fixed (no
//!   collider on a dynamic or kinematic body);
//! - the ray hit the top of a cuboid collider whose rotation is exactly the identity (its top face
//!   is horizontal and its sides are along the world axes, like the default ground), or hit
//!   nothing at all;
//! - and some square around the aircraft (in x and z, with no limit in height) is clear of every
//!   other scene collider that could be hit first: every collider whose bounding box reaches up to
//!   [`AGL_TIE_MARGIN_M`] below that top (every collider at all, when nothing was hit), its box
//!   grown by [`AGL_TIE_MARGIN_M`]. The square's half side is the distance, along x or z, from
//!   the aircraft to the nearest such box.
//!
//! While the aircraft stays inside that square, above the top and within the box's own footprint,
//! and the scene has not changed, the ray can only hit that top: the world then computes the AGL
//! as rapier's ray against an axis-aligned box computes its time of impact, `(y − c_y) − h_y`
//! (`c` the box's centre, `h` its half extents, `y` the aircraft origin's height), capped at
//! [`MAX_AGL_M`] (or reads [`MAX_AGL_M`] when nothing is below). That is the same arithmetic on
//! the same numbers, so **the cached AGL has the ray's bits**, not just a value near them: the
//! error bound is zero, and a run with the cache flies bit for bit as one that casts every tick
//! (`tests/rapier_agl_cache.rs` checks it tick by tick over flat ground, over a raised block and a
//! ball hill, and down to touchdown). Anywhere else (over a ball, a mesh or a rotated box, near an
//! edge, below the top) the ray is cast every tick, as before.
//!
//! Over the default ground (a 40 km slab) an aircraft at the origin is certified for 20 km in x
//! and z: it casts one ray, then none until it flies out of that square or the scene changes.
//!
//! # When the scene changes
//!
//! Each step the world hashes the scene it casts into ([`scene_key`]): every scene collider's
//! handle, shape type, pose and either its half extents (a cuboid) or its bounding box (any other
//! shape, which only ever counts as an obstacle, through its box). A cache written for another key
//! is ignored. So adding, removing, moving, resizing, disabling or regrouping a scene collider
//! between steps makes every aircraft cast its ray again at the next tick.
//!
//! The landing gear is not affected: its strut rays ([`crate::gear`]) are cast every tick.
//!
//! # Snapshots
//!
//! The cache is not saved (`serde(skip)`): a restored aircraft casts its ray once more at its
//! next tick and certifies again. Since the cached AGL and the ray's are the same bits, that
//! changes nothing in the run.
//!
//! [`AGL_BRUTE_FORCE_MAX_COLLIDERS`]: super::AGL_BRUTE_FORCE_MAX_COLLIDERS

use pfc_core::math::{self, Real, Vec3};
use rapier3d::prelude::*;

use super::config::MAX_AGL_M;
use crate::convert;

/// How far below a certified top another collider's bounding box may reach before it counts as
/// an obstacle, and how much every obstacle's box is grown, m. A box whose top is within a hair
/// of the certified one could give the ray a time of impact that ties or undercuts it by a
/// rounding; 1 cm is far above any float rounding at the heights the world flies (an ulp of
/// 10 km in f32 is 1 mm) and far below any feature a scene models.
pub const AGL_TIE_MARGIN_M: Real = 0.01;

/// The flat top the last ray hit: an axis-aligned cuboid collider's centre and half extents, m.
#[derive(Clone, Copy, Debug, PartialEq)]
struct FlatTop {
    centre: Vec3,
    half: Vec3,
}

/// What an aircraft's last AGL ray certified (see the [module](self) docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AglCache {
    /// The [`scene_key`] of the scene it was certified in.
    key: u64,
    /// The box top the ray hit, or `None`: nothing below.
    top: Option<FlatTop>,
    /// The centre of the obstacle-free square (x, z), m.
    x: Real,
    z: Real,
    /// Its half side, m.
    clear: Real,
}

impl AglCache {
    /// The AGL at `from`, m, when this cache answers for it (the scene's key is `key`): the ray's
    /// own bits. `None`: cast the ray.
    #[inline]
    pub(crate) fn agl(&self, key: u64, from: Vec3) -> Option<Real> {
        // Written so that a NaN anywhere fails a comparison and falls back to the ray.
        let inside = (from.x - self.x).abs() < self.clear && (from.z - self.z).abs() < self.clear;
        if key != self.key || !inside {
            return None;
        }
        let Some(top) = self.top else {
            return Some(MAX_AGL_M);
        };
        // rapier's ray against an axis-aligned box: the origin in the box's frame, the footprint
        // test along x and z, then the time of impact along −y.
        let (lx, lz) = (from.x - top.centre.x, from.z - top.centre.z);
        let footprint = lx.abs() <= top.half.x && lz.abs() <= top.half.z;
        if !footprint {
            return None;
        }
        let toi = (from.y - top.centre.y) - top.half.y;
        // Below the top (inside the box, where the solid ray reads 0), or not a number: the ray.
        if toi.is_nan() || toi < 0.0 {
            return None;
        }
        Some(toi.min(MAX_AGL_M))
    }
}

/// A hash of the scene colliders the AGL rays see (see the [module](self) docs): FNV-1a over 32-bit
/// words of each one's handle, shape type, pose and half extents or bounding box.
pub(crate) fn scene_key(colliders: &ColliderSet, scene: &[ColliderHandle]) -> u64 {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    let mut h = OFFSET;
    let mut word = |w: u32| h = (h ^ u64::from(w)).wrapping_mul(PRIME);
    for handle in scene {
        let (index, generation) = handle.into_raw_parts();
        word(index);
        word(generation);
        let Some(c) = colliders.get(*handle) else {
            continue;
        };
        word(c.shape().shape_type() as u32);
        let p = c.position();
        for x in [p.translation.x, p.translation.y, p.translation.z] {
            word(x.to_bits());
        }
        for x in [p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w] {
            word(x.to_bits());
        }
        if let Some(cuboid) = c.shape().as_cuboid() {
            let e = cuboid.half_extents;
            for x in [e.x, e.y, e.z] {
                word(x.to_bits());
            }
        } else {
            let b = c.compute_aabb();
            for x in [b.mins.x, b.mins.y, b.mins.z, b.maxs.x, b.maxs.y, b.maxs.z] {
                word(x.to_bits());
            }
        }
    }
    h
}

/// The AGL ray from `from` into the `scene` colliders one by one, as
/// [`crate::agl::height_above_ground`] casts it (the same calls and the same minimum, so the same
/// bits), and what it certifies for the scene of key `key`: `None` when nothing can be cached.
pub(crate) fn cast_and_certify(
    colliders: &ColliderSet,
    scene: &[ColliderHandle],
    exclude: Option<RigidBodyHandle>,
    from: Vec3,
    key: u64,
) -> (Real, Option<AglCache>) {
    if !math::is_finite_vec(&from) {
        return (MAX_AGL_M, None);
    }
    let ray = Ray::new(convert::to_rapier_vec(from), Vector::new(0.0, -1.0, 0.0));
    let mut agl = MAX_AGL_M;
    let mut hit: Option<&Collider> = None;
    let seen = || {
        scene
            .iter()
            .filter_map(|h| colliders.get(*h))
            .filter(|c| exclude.is_none() || c.parent() != exclude)
    };
    for c in seen() {
        if let Some(toi) = c.shape().cast_ray(c.position(), &ray, MAX_AGL_M, true) {
            // `Real::min` as the fold of `cast_among`: the first of equal times stays.
            if toi < agl || (hit.is_none() && toi == agl) {
                hit = Some(c);
            }
            agl = agl.min(toi);
        }
    }
    let top = match hit {
        None => None,
        Some(c) => match flat_top(c) {
            Some(t) => Some(t),
            None => return (agl, None),
        },
    };
    // Colliders the ray could meet before the top (any, when nothing was hit).
    let floor = top.map_or(Real::NEG_INFINITY, |t| {
        t.centre.y + t.half.y - AGL_TIE_MARGIN_M
    });
    let mut clear = Real::INFINITY;
    for c in seen() {
        if hit.is_some_and(|h| std::ptr::eq(h, c)) {
            continue;
        }
        let b = c.compute_aabb().loosened(AGL_TIE_MARGIN_M);
        if b.maxs.y < floor {
            continue;
        }
        let dx = (b.mins.x - from.x).max(from.x - b.maxs.x);
        let dz = (b.mins.z - from.z).max(from.z - b.maxs.z);
        clear = clear.min(dx.max(dz));
    }
    if clear.is_nan() || clear <= 0.0 {
        return (agl, None);
    }
    let cache = AglCache {
        key,
        top,
        x: from.x,
        z: from.z,
        clear,
    };
    // The cache must give the ray's answer where it was written; if it does not, it is not used.
    let ok = cache.agl(key, from) == Some(agl);
    (agl, ok.then_some(cache))
}

/// The collider's top when it is a cuboid with exactly the identity rotation.
fn flat_top(c: &Collider) -> Option<FlatTop> {
    let cuboid = c.shape().as_cuboid()?;
    let p = c.position();
    let r = p.rotation;
    if !(r.x == 0.0 && r.y == 0.0 && r.z == 0.0 && r.w == 1.0) {
        return None;
    }
    let e = cuboid.half_extents;
    Some(FlatTop {
        centre: Vec3::new(p.translation.x, p.translation.y, p.translation.z),
        half: Vec3::new(e.x, e.y, e.z),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(builders: Vec<ColliderBuilder>) -> (ColliderSet, Vec<ColliderHandle>) {
        let mut set = ColliderSet::new();
        let handles = builders
            .into_iter()
            .map(|b| set.insert(b.build()))
            .collect();
        (set, handles)
    }

    /// Over the default ground (a 20 km half-side slab, top at y = 0) from (300, 800, −500): the
    /// ray reads 800 m, the square is clear to infinity (no other collider), and the box's own
    /// footprint bounds the cache: it answers at (19 999, 5, 0), not at (20 001, 5, 0).
    #[test]
    fn the_default_ground_is_one_flat_top_20_km_wide() {
        let (set, h) = scene(vec![
            ColliderBuilder::cuboid(20_000.0, 2.0, 20_000.0)
                .translation(Vector::new(0.0, -2.0, 0.0)),
        ]);
        let key = scene_key(&set, &h);
        let (agl, cache) = cast_and_certify(&set, &h, None, Vec3::new(300.0, 800.0, -500.0), key);
        assert_eq!(agl, 800.0);
        let cache = cache.expect("a flat top");
        assert_eq!(cache.clear, Real::INFINITY);
        assert_eq!(cache.agl(key, Vec3::new(19_999.0, 5.0, 0.0)), Some(5.0));
        assert_eq!(cache.agl(key, Vec3::new(20_001.0, 5.0, 0.0)), None);
        assert_eq!(cache.agl(key ^ 1, Vec3::new(300.0, 800.0, -500.0)), None);
        // Inside the slab (the solid ray reads 0 there) and NaN: the ray decides.
        assert_eq!(cache.agl(key, Vec3::new(0.0, -1.0, 0.0)), None);
        assert_eq!(cache.agl(key, Vec3::new(0.0, Real::NAN, 0.0)), None);
    }

    /// A 40 m block (half extents 50, 20, 50 at x = 1000, on the ground) next to the aircraft at
    /// x = 700: the block's box, grown by 1 cm, starts at x = 949.99, so the square is clear for
    /// 249.99 m along x; over the block's own top (y = 40) from x = 1000 the ground below has
    /// no obstacle left (the slab is below 40 − 0.01).
    #[test]
    fn a_raised_block_bounds_the_square_over_the_ground_beside_it() {
        let (set, h) = scene(vec![
            ColliderBuilder::cuboid(20_000.0, 2.0, 20_000.0)
                .translation(Vector::new(0.0, -2.0, 0.0)),
            ColliderBuilder::cuboid(50.0, 20.0, 50.0).translation(Vector::new(1000.0, 20.0, 0.0)),
        ]);
        let key = scene_key(&set, &h);
        let (agl, cache) = cast_and_certify(&set, &h, None, Vec3::new(700.0, 100.0, 0.0), key);
        assert_eq!(agl, 100.0);
        let clear = cache.unwrap().clear;
        assert!((clear - 249.99).abs() < 1e-3, "{clear}");
        let (agl, cache) = cast_and_certify(&set, &h, None, Vec3::new(1000.0, 100.0, 0.0), key);
        assert_eq!(agl, 60.0);
        let c = cache.unwrap();
        assert_eq!(c.clear, Real::INFINITY);
        // Off the block's 50 m half side the footprint test sends it back to the ray.
        assert_eq!(c.agl(key, Vec3::new(1049.0, 100.0, 0.0)), Some(60.0));
        assert_eq!(c.agl(key, Vec3::new(1051.0, 100.0, 0.0)), None);
    }

    /// Over a ball (a round hill) nothing is cached: its top is not flat; and a rotated box is not
    /// either.
    #[test]
    fn round_and_rotated_tops_are_cast_every_tick() {
        let (set, h) = scene(vec![ColliderBuilder::ball(100.0)]);
        let key = scene_key(&set, &h);
        let (agl, cache) = cast_and_certify(&set, &h, None, Vec3::new(0.0, 150.0, 0.0), key);
        assert_eq!((agl, cache), (50.0, None));
        let (set, h) = scene(vec![
            ColliderBuilder::cuboid(10.0, 1.0, 10.0).rotation(Vector::new(0.0, 0.3, 0.0)),
        ]);
        let key = scene_key(&set, &h);
        let (_, cache) = cast_and_certify(&set, &h, None, Vec3::new(0.0, 150.0, 0.0), key);
        assert_eq!(cache, None);
    }

    /// Moving a collider changes the key; an empty scene certifies "nothing below" everywhere.
    #[test]
    fn a_moved_collider_changes_the_key_and_an_empty_scene_reads_max_agl() {
        let (mut set, h) = scene(vec![ColliderBuilder::cuboid(10.0, 1.0, 10.0)]);
        let before = scene_key(&set, &h);
        set.get_mut(h[0])
            .unwrap()
            .set_translation(Vector::new(0.0, 0.5, 0.0));
        assert_ne!(scene_key(&set, &h), before);
        let empty = ColliderSet::new();
        let key = scene_key(&empty, &[]);
        let (agl, cache) = cast_and_certify(&empty, &[], None, Vec3::new(0.0, 10.0, 0.0), key);
        assert_eq!(agl, MAX_AGL_M);
        assert_eq!(
            cache.unwrap().agl(key, Vec3::new(5.0e4, -3.0, 1.0)),
            Some(MAX_AGL_M)
        );
    }
}
