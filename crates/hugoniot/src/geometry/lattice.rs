//! The lattice fill (docs/scenario.md `[[bodies]]`: "The lattice is cut by the shape").

use super::Shape;
use rayon::prelude::*;

/// Relative tolerance on a site index: a site within `1e-9` lattice cells of the bounding
/// box's face is still generated (and then [`Shape::contains`] decides), so float rounding
/// in `(max - origin) / spacing` neither drops nor adds a layer.
const INDEX_TOLERANCE: f64 = 1e-9;

/// The range of lattice indices `i` (half-open, `lo..hi`) whose sites
/// `origin + (i + 1/2) spacing` lie within `[min, max]` on one axis, up to a relative
/// tolerance of `1e-9` cells. For an aligned box (`origin = min`, `(max - min)/spacing`
/// an integer `N` up to rounding) this is exactly `0..N`. Empty (`lo >= hi`) when the
/// interval is empty or not finite.
pub fn lattice_axis_range(min: f64, max: f64, origin: f64, spacing: f64) -> (i64, i64) {
    if !(min.is_finite() && max.is_finite() && origin.is_finite()) || spacing <= 0.0 || max < min {
        return (0, 0);
    }
    let u_lo = (min - origin) / spacing - 0.5;
    let u_hi = (max - origin) / spacing - 0.5;
    let lo = (u_lo - INDEX_TOLERANCE * u_lo.abs().max(1.0)).ceil();
    let hi = (u_hi + INDEX_TOLERANCE * u_hi.abs().max(1.0)).floor() + 1.0;
    if hi <= lo {
        return (0, 0);
    }
    (lo as i64, hi as i64)
}

/// Fill `shape` with a cubic (square in 2D) lattice of the given `spacing` (m).
///
/// Sites sit at `origin + (i + 1/2) spacing` in each of the first `dim` directions, where
/// `origin` is `lattice_origin` (its first `dim` components) or, by default, the minimum
/// corner of [`Shape::bounding_box`]. Every site in the bounding box is tried and kept
/// where [`Shape::contains`]; components at and beyond `dim` are zero.
///
/// Order: lexicographic with x fastest and the last axis (y in 2D, z in 3D) slowest, i.e.
/// index `ix + nx (iy + ny iz)`. The result is the same for any thread count.
///
/// A box `[0, L]` with the default origin holds exactly `L/spacing` sites per axis (the
/// first at `spacing/2`), e.g. 4000 for `[0, 50 mm]` at 12.5 um.
pub fn lattice_fill(
    shape: &Shape,
    spacing: f64,
    lattice_origin: Option<&[f64]>,
    dim: usize,
) -> Vec<[f64; 3]> {
    assert!(
        (1..=3).contains(&dim),
        "dimension must be 1, 2 or 3, got {dim}"
    );
    let (bmin, bmax) = shape.bounding_box(dim);
    let mut origin = [0.0; 3];
    for k in 0..dim {
        origin[k] = match lattice_origin {
            Some(o) => o.get(k).copied().unwrap_or(0.0),
            None => bmin[k],
        };
    }
    let mut lo = [0i64; 3];
    let mut n = [1usize; 3];
    for k in 0..dim {
        let (a, b) = lattice_axis_range(bmin[k], bmax[k], origin[k], spacing);
        lo[k] = a;
        n[k] = (b - a) as usize;
        if n[k] == 0 {
            return Vec::new();
        }
    }
    let slowest = dim - 1;
    let site = move |idx: [usize; 3]| {
        let mut p = [0.0; 3];
        for k in 0..dim {
            p[k] = origin[k] + ((lo[k] + idx[k] as i64) as f64 + 0.5) * spacing;
        }
        p
    };
    (0..n[slowest])
        .into_par_iter()
        .flat_map_iter(|s| {
            // Everything below the slowest axis, x fastest.
            let inner: usize = n[..slowest].iter().product();
            (0..inner).filter_map(move |j| {
                let mut idx = [0usize; 3];
                let mut rest = j;
                for k in 0..slowest {
                    idx[k] = rest % n[k];
                    rest /= n[k];
                }
                idx[slowest] = s;
                let p = site(idx);
                shape.contains(&p, dim).then_some(p)
            })
        })
        .collect()
}

/// The edge of the blocks of `block_order`, in lattice spacings. Measured on impact-3d
/// (321 552 particles) and the same impact at twice the spacing (40 224), side by side with
/// the lattice's order: blocks of 24 made the step 6% and 2% faster; of 12, 5% faster and
/// 2% slower; of 6, slower.
pub const BLOCK_SPACINGS: f64 = 24.0;

/// Reorder 3D sites into cubic blocks of `edge` (m): the blocks in Morton (Z) order, the
/// sites of a block in their order before (the lattice's, x fastest). The pair loops visit
/// the particles in index order, and in the lattice's order the neighbours of a plate's
/// row lie a whole layer of the plate apart in memory, and on the 321 552-particle
/// impact-3d every stage that reads the neighbours is slower for it (pass 2 7%, the
/// neighbour search 6%). Deterministic: a stable sort on the block's key (in parallel).
pub fn block_order(pts: &mut [[f64; 3]], edge: f64) {
    if pts.is_empty() || edge.is_nan() || edge <= 0.0 {
        return;
    }
    let mut lo = [f64::INFINITY; 3];
    for q in pts.iter() {
        for a in 0..3 {
            lo[a] = lo[a].min(q[a]);
        }
    }
    // 21 bits a block coordinate, interleaved z y x from the top.
    let key = |q: &[f64; 3]| -> u64 {
        let mut k = 0u64;
        for a in 0..3 {
            let c = (((q[a] - lo[a]) / edge) as u64).min((1 << 21) - 1);
            for bit in 0..21 {
                k |= ((c >> bit) & 1) << (3 * bit + a);
            }
        }
        k
    };
    pts.par_sort_by_cached_key(key);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn boxed(min: &[f64], max: &[f64]) -> Shape {
        Shape::Box {
            min: min.to_vec(),
            max: max.to_vec(),
        }
    }

    #[test]
    fn seed_000_counts_in_1d() {
        let target = lattice_fill(&boxed(&[0.0], &[50.0e-3]), 12.5e-6, None, 1);
        assert_eq!(target.len(), 4000);
        assert!((target[0][0] - 6.25e-6).abs() < 1e-18);
        assert!(target[3999][0] < 50.0e-3);
        let flyer = lattice_fill(&boxed(&[-5.0e-3], &[0.0]), 12.5e-6, None, 1);
        assert_eq!(flyer.len(), 400);
        assert!(flyer[399][0] < 0.0);
        // Seed 001's spacing in the flyer of VALIDATION V4-like setups.
        assert_eq!(
            lattice_fill(&boxed(&[-5.0e-3], &[0.0]), 1.25e-5, None, 1).len(),
            400
        );
    }

    #[test]
    fn seed_000_counts_in_2d() {
        let flyer = lattice_fill(
            &boxed(&[-5.0e-3, -50.0e-3], &[0.0, 50.0e-3]),
            0.5e-3,
            None,
            2,
        );
        assert_eq!(flyer.len(), 2000);
        let target = boxed(&[0.0, -50.0e-3], &[100.0e-3, 50.0e-3]);
        assert_eq!(lattice_fill(&target, 0.5e-3, None, 2).len(), 40000);
        // docs/validation.md V3: a circular hole of radius 20 mm at the target's centre.
        let hole = Shape::Sphere {
            center: vec![50.0e-3, 0.0],
            radius: 20.0e-3,
        };
        let holed = Shape::Difference(vec![target, hole]);
        assert_eq!(lattice_fill(&holed, 0.5e-3, None, 2).len(), 34976);
    }

    #[test]
    fn order_is_x_fastest() {
        let p = lattice_fill(&boxed(&[0.0, 0.0, 0.0], &[3.0, 2.0, 2.0]), 1.0, None, 3);
        assert_eq!(p.len(), 12);
        assert_eq!(p[0], [0.5, 0.5, 0.5]);
        assert_eq!(p[1], [1.5, 0.5, 0.5]);
        assert_eq!(p[3], [0.5, 1.5, 0.5]);
        assert_eq!(p[6], [0.5, 0.5, 1.5]);
        assert_eq!(p[11], [2.5, 1.5, 1.5]);
    }

    #[test]
    fn lattice_origin_shifts_sites() {
        // Origin on a symmetry plane at x = 0 for a box that starts below it.
        let p = lattice_fill(&boxed(&[-1.0], &[1.0]), 0.5, Some(&[0.0]), 1);
        let xs: Vec<f64> = p.iter().map(|q| q[0]).collect();
        assert_eq!(xs, vec![-0.75, -0.25, 0.25, 0.75]);
        // Origin offset by a quarter cell: sites are not symmetric about the box.
        let p = lattice_fill(&boxed(&[0.0], &[1.0]), 0.5, Some(&[0.125]), 1);
        let xs: Vec<f64> = p.iter().map(|q| q[0]).collect();
        assert_eq!(xs, vec![0.375, 0.875]);
    }

    #[test]
    fn boxes_sharing_a_face_never_share_a_site() {
        // Sites fall exactly on the face x = 1 with this origin; the half-open rule gives
        // each of them to one box only.
        let a = boxed(&[0.0, 0.0], &[1.0, 1.0]);
        let b = boxed(&[1.0, 0.0], &[2.0, 1.0]);
        let o: &[f64] = &[-0.125, 0.0];
        let na = lattice_fill(&a, 0.25, Some(o), 2).len();
        let nb = lattice_fill(&b, 0.25, Some(o), 2).len();
        let nu = lattice_fill(&Shape::Union(vec![a, b]), 0.25, Some(o), 2).len();
        assert_eq!(na + nb, nu);
        assert_eq!(nu, 8 * 4);
    }

    #[test]
    fn axis_range_tolerates_rounding() {
        assert_eq!(lattice_axis_range(0.0, 50.0e-3, 0.0, 12.5e-6), (0, 4000));
        assert_eq!(lattice_axis_range(-5.0e-3, 0.0, -5.0e-3, 12.5e-6), (0, 400));
        assert_eq!(lattice_axis_range(0.0, 0.1, 0.0, 0.1 / 3.0), (0, 3));
        assert_eq!(lattice_axis_range(1.0, 0.0, 0.0, 0.1), (0, 0));
        assert_eq!(
            lattice_axis_range(f64::INFINITY, f64::NEG_INFINITY, 0.0, 0.1),
            (0, 0)
        );
    }

    #[test]
    fn capsule_volume_matches_analytic() {
        let (r, l, dx) = (1.0e-3, 5.0e-3, 0.05e-3);
        let c = Shape::Capsule {
            base: vec![0.1e-3, -0.2e-3, 0.3e-3],
            axis: vec![1.0, 2.0, 2.0],
            radius: r,
            length: l,
        };
        let n = lattice_fill(&c, dx, None, 3).len() as f64;
        let v = std::f64::consts::PI * r * r * (l - 2.0 * r)
            + 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let rel = (n * dx.powi(3) - v).abs() / v;
        assert!(rel < 0.02, "relative volume error {rel}");
    }

    #[test]
    fn shell_and_cylinder_volumes() {
        let dx = 0.02;
        let s = Shape::Shell {
            center: vec![0.0, 0.0, 0.0],
            outer_radius: 1.0,
            thickness: 0.3,
        };
        let v = 4.0 / 3.0 * std::f64::consts::PI * (1.0 - 0.7f64.powi(3));
        let n = lattice_fill(&s, dx, None, 3).len() as f64;
        assert!((n * dx.powi(3) - v).abs() / v < 0.02);
        let c = Shape::Cylinder {
            base: vec![0.0, 0.0, 0.0],
            axis: vec![0.0, 1.0, 0.0],
            radius: 0.5,
            length: 1.0,
        };
        let v = std::f64::consts::PI * 0.25;
        let n = lattice_fill(&c, dx, None, 3).len() as f64;
        assert!((n * dx.powi(3) - v).abs() / v < 0.02);
        // A ring in 2D.
        let ring = Shape::Shell {
            center: vec![0.0, 0.0],
            outer_radius: 1.0,
            thickness: 0.3,
        };
        let a = std::f64::consts::PI * (1.0 - 0.49);
        let n = lattice_fill(&ring, dx, None, 2).len() as f64;
        assert!((n * dx * dx - a).abs() / a < 0.01);
    }

    #[test]
    fn blocks_keep_the_sites_and_the_lattice_order_inside_each_block() {
        // A 30 x 20 x 10 lattice in blocks of 8 spacings.
        let mut pts: Vec<[f64; 3]> = (0..10)
            .flat_map(|z| {
                (0..20).flat_map(move |y| (0..30).map(move |x| [x as f64, y as f64, z as f64]))
            })
            .collect();
        let before = pts.clone();
        block_order(&mut pts, 8.0);
        let mut a = pts.clone();
        let mut b = before;
        let cmp = |p: &[f64; 3], q: &[f64; 3]| p.partial_cmp(q).unwrap();
        a.sort_by(cmp);
        b.sort_by(cmp);
        assert_eq!(a, b, "the same sites");
        let block = |p: &[f64; 3]| [0, 1, 2].map(|k| (p[k] / 8.0) as i64);
        // Each block's sites are contiguous, in lattice order (z, then y, then x).
        let mut seen = std::collections::HashSet::new();
        for w in pts.windows(2) {
            if block(&w[0]) == block(&w[1]) {
                let order = |p: &[f64; 3]| (p[2], p[1], p[0]);
                assert!(order(&w[0]) < order(&w[1]), "{:?} before {:?}", w[0], w[1]);
            } else {
                assert!(seen.insert(block(&w[0])), "block {:?} split", block(&w[0]));
            }
        }
        // The first blocks are the Morton order's: (0,0,0), (1,0,0), (0,1,0), (1,1,0), (0,0,1).
        let mut firsts = vec![block(&pts[0])];
        for p in &pts {
            if *firsts.last().unwrap() != block(p) {
                firsts.push(block(p));
            }
        }
        assert_eq!(
            &firsts[..5],
            &[[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1]]
        );
    }
}
