//! Rigid transforms of a filled body: rotation about its centroid, translation, and the
//! rigid-body velocity field of an initial spin (docs/scenario.md `[[bodies]]` `rotate`,
//! `translate`, `angular_velocity`).

/// The mean of the points (zero for an empty slice).
pub fn centroid(points: &[[f64; 3]]) -> [f64; 3] {
    if points.is_empty() {
        return [0.0; 3];
    }
    let mut c = [0.0; 3];
    for p in points {
        for k in 0..3 {
            c[k] += p[k];
        }
    }
    let n = points.len() as f64;
    [c[0] / n, c[1] / n, c[2] / n]
}

/// Whether `axis` is a rotation axis that makes sense in 2D (plane x-y): the z axis or its
/// negative. Accepts three components with x = y = 0 and z != 0 (up to a relative
/// `1e-12`), or a single non-zero component read as z. Any other axis in a 2D scenario is
/// an error the scenario validator should report (it would rotate particles out of plane).
pub fn rotation_valid_in_2d(axis: &[f64]) -> bool {
    match axis {
        [z] => *z != 0.0 && z.is_finite(),
        [x, y, z] => {
            let n = (x * x + y * y + z * z).sqrt();
            n > 0.0 && n.is_finite() && x.abs() <= 1e-12 * n && y.abs() <= 1e-12 * n
        }
        _ => false,
    }
}

/// Rotate `points` by `degrees` about the line through `center` along `axis`, by
/// Rodrigues' formula `v' = v cos(th) + (k x v) sin(th) + k (k . v)(1 - cos(th))` with
/// `k = axis / |axis|` and `v = p - center` (right-handed: positive angles turn
/// counter-clockwise looking down the axis).
///
/// In 2D only the sign of the axis's z component (its last component) is used, so the
/// rotation stays in the x-y plane; check [`rotation_valid_in_2d`] first. In 1D, and for a
/// zero axis, nothing happens.
pub fn rotate_points(
    points: &mut [[f64; 3]],
    axis: &[f64],
    degrees: f64,
    center: &[f64; 3],
    dim: usize,
) {
    let theta = degrees.to_radians();
    let (s, c) = theta.sin_cos();
    match dim {
        2 => {
            let z = axis.last().copied().unwrap_or(0.0);
            if z == 0.0 {
                return;
            }
            let s = s * z.signum();
            for p in points.iter_mut() {
                let (x, y) = (p[0] - center[0], p[1] - center[1]);
                p[0] = center[0] + c * x - s * y;
                p[1] = center[1] + s * x + c * y;
            }
        }
        3 => {
            let a = [
                axis.first().copied().unwrap_or(0.0),
                axis.get(1).copied().unwrap_or(0.0),
                axis.get(2).copied().unwrap_or(0.0),
            ];
            let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            if n == 0.0 {
                return;
            }
            let k = [a[0] / n, a[1] / n, a[2] / n];
            for p in points.iter_mut() {
                let v = [p[0] - center[0], p[1] - center[1], p[2] - center[2]];
                let kxv = cross(&k, &v);
                let kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
                for i in 0..3 {
                    p[i] = center[i] + v[i] * c + kxv[i] * s + k[i] * kv * (1.0 - c);
                }
            }
        }
        _ => {}
    }
}

/// The body transform of docs/scenario.md, applied after the lattice fill: first the optional
/// rotation `(axis, degrees)` about the body's [`centroid`] (see [`rotate_points`] for the
/// 1D/2D rules), then the translation (its first `dim` components; missing ones are 0).
pub fn transform_points(
    points: &mut [[f64; 3]],
    rotate: Option<(&[f64], f64)>,
    translate: &[f64],
    dim: usize,
) {
    if let Some((axis, degrees)) = rotate {
        if degrees != 0.0 {
            let c = centroid(points);
            rotate_points(points, axis, degrees, &c, dim);
        }
    }
    for p in points.iter_mut() {
        for (k, t) in translate.iter().enumerate().take(dim) {
            p[k] += t;
        }
    }
}

/// The velocity `omega x r` (m/s) of a point `p` of a body spinning about `centroid` with
/// `angular_velocity` (rad/s), `r = p - centroid`.
///
/// 3D: `angular_velocity` has three components. 2D: one component, the spin about z
/// (a three-component vector is read by its z component), giving `(-w r_y, w r_x, 0)`.
/// 1D, or an empty `angular_velocity`: zero.
pub fn rigid_velocity(
    p: &[f64; 3],
    centroid: &[f64; 3],
    angular_velocity: &[f64],
    dim: usize,
) -> [f64; 3] {
    let r = [p[0] - centroid[0], p[1] - centroid[1], p[2] - centroid[2]];
    match (dim, angular_velocity) {
        (2, [.., w]) => [-w * r[1], w * r[0], 0.0],
        (3, [wx, wy, wz]) => cross(&[*wx, *wy, *wz], &r),
        _ => [0.0; 3],
    }
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{lattice_fill, Shape};

    fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    }

    #[test]
    fn rotation_keeps_distances_and_centroid_3d() {
        let shape = Shape::Box {
            min: vec![0.0, 0.0, 0.0],
            max: vec![3.0, 2.0, 1.0],
        };
        let orig = lattice_fill(&shape, 0.5, None, 3);
        let mut p = orig.clone();
        transform_points(&mut p, Some((&[1.0, 2.0, -0.5], 37.0)), &[0.0, 0.0, 0.0], 3);
        for i in (0..p.len()).step_by(7) {
            for j in (0..p.len()).step_by(5) {
                assert!((dist(&p[i], &p[j]) - dist(&orig[i], &orig[j])).abs() < 1e-12);
            }
        }
        let (c0, c1) = (centroid(&orig), centroid(&p));
        assert!(dist(&c0, &c1) < 1e-12);
        assert!(dist(&orig[0], &p[0]) > 0.1);
    }

    #[test]
    fn rotation_about_z_is_right_handed() {
        let mut p = vec![[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]];
        transform_points(&mut p, Some((&[0.0, 0.0, 1.0], 90.0)), &[0.0, 0.0, 0.0], 3);
        assert!(dist(&p[0], &[0.0, 1.0, 0.0]) < 1e-15);
        let mut q = vec![[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]];
        transform_points(&mut q, Some((&[0.0, 0.0, 1.0], 90.0)), &[10.0, 0.0], 2);
        assert!(dist(&q[0], &[10.0, 1.0, 0.0]) < 1e-15);
        assert!(dist(&q[1], &[10.0, -1.0, 0.0]) < 1e-15);
        let mut r = vec![[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]];
        transform_points(&mut r, Some((&[0.0, 0.0, -1.0], 90.0)), &[], 2);
        assert!(dist(&r[0], &[0.0, -1.0, 0.0]) < 1e-15);
    }

    #[test]
    fn translate_only_and_1d() {
        let mut p = vec![[1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
        transform_points(&mut p, Some((&[0.0, 0.0, 1.0], 45.0)), &[0.5], 1);
        assert_eq!(p, vec![[1.5, 0.0, 0.0], [2.5, 0.0, 0.0]]);
    }

    #[test]
    fn valid_2d_axes() {
        assert!(rotation_valid_in_2d(&[0.0, 0.0, 1.0]));
        assert!(rotation_valid_in_2d(&[0.0, 0.0, -2.0]));
        assert!(rotation_valid_in_2d(&[1.0]));
        assert!(!rotation_valid_in_2d(&[0.0, 1.0, 0.0]));
        assert!(!rotation_valid_in_2d(&[0.1, 0.0, 1.0]));
        assert!(!rotation_valid_in_2d(&[0.0, 0.0, 0.0]));
        assert!(!rotation_valid_in_2d(&[]));
    }

    #[test]
    fn rigid_velocity_is_omega_cross_r() {
        let c = [1.0, 1.0, 1.0];
        let v = rigid_velocity(&[2.0, 1.0, 1.0], &c, &[0.0, 0.0, 3.0], 3);
        assert_eq!(v, [0.0, 3.0, 0.0]);
        let v = rigid_velocity(&[1.0, 2.0, 1.0], &c, &[3.0, 0.0, 0.0], 3);
        assert_eq!(v, [0.0, 0.0, 3.0]);
        let v = rigid_velocity(&[1.0, 3.0, 0.0], &[1.0, 1.0, 0.0], &[2.0], 2);
        assert_eq!(v, [-4.0, 0.0, 0.0]);
        assert_eq!(
            rigid_velocity(&[5.0, 0.0, 0.0], &[0.0; 3], &[], 1),
            [0.0; 3]
        );
        assert_eq!(
            rigid_velocity(&[5.0, 0.0, 0.0], &[0.0; 3], &[], 2),
            [0.0; 3]
        );
    }
}
