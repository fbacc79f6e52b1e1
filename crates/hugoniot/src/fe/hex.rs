//! The 8-node hexahedron with one-point (reduced) integration and Flanagan & Belytschko
//! (1981) hourglass control: its geometry (docs/theory.md section 15).
//!
//! Node order: the face zeta = -1 counter-clockwise seen from +zeta, then the face
//! zeta = +1 in the same order; natural coordinates
//!
//! ```text
//!   node   0   1   2   3   4   5   6   7
//!   xi    -1  +1  +1  -1  -1  +1  +1  -1
//!   eta   -1  -1  +1  +1  -1  -1  +1  +1
//!   zeta  -1  -1  -1  -1  +1  +1  +1  +1
//! ```
//!
//! The element's gradient operator is the *uniform* (mean) gradient of Flanagan &
//! Belytschko, b_iI = (1/V) int_V dN_I/dx_i dV: the velocity gradient it gives is the
//! element's mean, exact for every linear field on any shape (the patch test), and
//! sum_I b_iI = 0, sum_I b_iI x_jI = delta_ij. It is integrated here exactly, by the
//! 2 x 2 x 2 Gauss rule: det(J) dN_I/dx_i is a polynomial of degree at most 2 in each
//! natural coordinate, which that rule integrates exactly.
//!
//! The four hourglass base vectors are the nodal values of eta zeta, zeta xi, xi eta and
//! xi eta zeta; Flanagan & Belytschko's hourglass shape vectors
//! gamma_aI = (h_aI - (sum_J h_aJ x_jJ) b_jI) / 8 are orthogonal to every linear field
//! (sum_I gamma_aI x_jI = 0), so a linear velocity field (a uniform strain rate, a rigid
//! motion) has no hourglass rate.

/// The natural coordinates of the nodes.
pub const NATURAL: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

/// The hourglass base vectors h_a (nodal values of eta zeta, zeta xi, xi eta, xi eta zeta).
pub const HOURGLASS_BASE: [[f64; 8]; 4] = [
    [1.0, 1.0, -1.0, -1.0, -1.0, -1.0, 1.0, 1.0],
    [1.0, -1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0],
    [1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0, 1.0, 1.0, -1.0, 1.0, -1.0],
];

/// The six faces, each as four local nodes counter-clockwise seen from outside the
/// element (so that their normal, by the right-hand rule, points outwards).
pub const FACES: [[usize; 4]; 6] = [
    [0, 3, 2, 1], // zeta = -1
    [4, 5, 6, 7], // zeta = +1
    [0, 1, 5, 4], // eta = -1
    [2, 3, 7, 6], // eta = +1
    [0, 4, 7, 3], // xi = -1
    [1, 2, 6, 5], // xi = +1
];

/// An element's nodal coordinates (or velocities), node by node.
pub type Nodes = [[f64; 3]; 8];

/// The element's geometry at one configuration.
#[derive(Debug, Clone, Copy)]
pub struct Geometry {
    /// Volume, m^3 (negative for an inverted element).
    pub volume: f64,
    /// The uniform gradient b_iI (`b[I][i]`), 1/m.
    pub b: Nodes,
    /// The smallest det(J) at the eight Gauss points and the eight corners over its mean
    /// (1 for a parallelepiped): at or below zero the element is inverted or degenerate.
    pub min_jacobian_ratio: f64,
}

/// The derivatives dN_I/d(xi, eta, zeta) at a point of natural coordinates `s`.
#[inline]
fn shape_derivatives(s: [f64; 3]) -> [[f64; 3]; 8] {
    let mut d = [[0.0; 3]; 8];
    for (i, n) in NATURAL.iter().enumerate() {
        let f = [1.0 + n[0] * s[0], 1.0 + n[1] * s[1], 1.0 + n[2] * s[2]];
        d[i] = [
            0.125 * n[0] * f[1] * f[2],
            0.125 * n[1] * f[0] * f[2],
            0.125 * n[2] * f[0] * f[1],
        ];
    }
    d
}

/// det(J) at natural coordinates `s`.
fn jacobian_det(x: &Nodes, s: [f64; 3]) -> f64 {
    let dn = shape_derivatives(s);
    let mut j = [[0.0; 3]; 3];
    for (node, d) in dn.iter().enumerate() {
        for r in 0..3 {
            for c in 0..3 {
                j[r][c] += d[r] * x[node][c];
            }
        }
    }
    dot(j[0], cross(j[1], j[2]))
}

/// The uniform gradient, the volume and the Jacobian ratio of the element at `x`.
pub fn geometry(x: &Nodes) -> Geometry {
    let g = 1.0 / 3f64.sqrt();
    let mut volume = 0.0;
    let mut b = [[0.0; 3]; 8];
    let mut dets = [0.0; 8];
    for (k, s) in NATURAL.iter().enumerate() {
        let p = [g * s[0], g * s[1], g * s[2]];
        let dn = shape_derivatives(p);
        // J[r][c] = d x_c / d s_r.
        let mut j = [[0.0; 3]; 3];
        for (node, d) in dn.iter().enumerate() {
            for r in 0..3 {
                for c in 0..3 {
                    j[r][c] += d[r] * x[node][c];
                }
            }
        }
        // The cofactors of J: det(J) J^-1 = adj(J), and det(J) dN/dx = adj(J) dN/ds.
        let adj = [
            [
                j[1][1] * j[2][2] - j[1][2] * j[2][1],
                j[0][2] * j[2][1] - j[0][1] * j[2][2],
                j[0][1] * j[1][2] - j[0][2] * j[1][1],
            ],
            [
                j[1][2] * j[2][0] - j[1][0] * j[2][2],
                j[0][0] * j[2][2] - j[0][2] * j[2][0],
                j[0][2] * j[1][0] - j[0][0] * j[1][2],
            ],
            [
                j[1][0] * j[2][1] - j[1][1] * j[2][0],
                j[0][1] * j[2][0] - j[0][0] * j[2][1],
                j[0][0] * j[1][1] - j[0][1] * j[1][0],
            ],
        ];
        let det = j[0][0] * adj[0][0] + j[0][1] * adj[1][0] + j[0][2] * adj[2][0];
        dets[k] = det;
        volume += det;
        // (adj(J) dN/ds)_i = sum_r adj[i][r] dN/ds_r (the Gauss weights are 1).
        for (node, d) in dn.iter().enumerate() {
            for i in 0..3 {
                b[node][i] += adj[i][0] * d[0] + adj[i][1] * d[1] + adj[i][2] * d[2];
            }
        }
    }
    let inv = if volume != 0.0 { 1.0 / volume } else { 0.0 };
    for row in b.iter_mut() {
        for v in row.iter_mut() {
            *v *= inv;
        }
    }
    let mean = volume / 8.0;
    // The corners too: an element can fold at a corner while its Gauss points are fine.
    let mut min_det = dets.iter().copied().fold(f64::INFINITY, f64::min);
    for s in NATURAL {
        min_det = min_det.min(jacobian_det(x, s));
    }
    Geometry {
        volume,
        b,
        min_jacobian_ratio: if mean != 0.0 {
            min_det / mean.abs()
        } else {
            0.0
        },
    }
}

/// The velocity gradient `l[a][b]` = d v_a / d x_b = sum_I v_aI b_bI.
#[inline]
pub fn velocity_gradient(v: &Nodes, b: &Nodes) -> [[f64; 3]; 3] {
    let mut l = [[0.0; 3]; 3];
    for node in 0..8 {
        for a in 0..3 {
            for c in 0..3 {
                l[a][c] += v[node][a] * b[node][c];
            }
        }
    }
    l
}

/// Flanagan & Belytschko's hourglass shape vectors gamma_aI at `x` with gradient `b`.
#[inline]
pub fn hourglass_shapes(x: &Nodes, b: &Nodes) -> [[f64; 8]; 4] {
    let mut gamma = [[0.0; 8]; 4];
    for (a, h) in HOURGLASS_BASE.iter().enumerate() {
        let mut hx = [0.0; 3];
        for node in 0..8 {
            for j in 0..3 {
                hx[j] += h[node] * x[node][j];
            }
        }
        for node in 0..8 {
            let mut s = h[node];
            for j in 0..3 {
                s -= hx[j] * b[node][j];
            }
            gamma[a][node] = 0.125 * s;
        }
    }
    gamma
}

/// The area vector of a face (four nodes counter-clockwise from outside): half the cross
/// product of its diagonals, m^2, pointing outwards.
#[inline]
pub fn face_area_vector(p: [[f64; 3]; 4]) -> [f64; 3] {
    let d1 = sub(p[2], p[0]);
    let d2 = sub(p[3], p[1]);
    let c = cross(d1, d2);
    [0.5 * c[0], 0.5 * c[1], 0.5 * c[2]]
}

/// The element's characteristic length for the time step, m: its volume over its largest
/// face area (as LS-DYNA takes it for solid elements).
pub fn characteristic_length(x: &Nodes, volume: f64) -> f64 {
    let mut largest = 0.0f64;
    for f in FACES {
        let a = face_area_vector([x[f[0]], x[f[1]], x[f[2]], x[f[3]]]);
        largest = largest.max(norm(a));
    }
    if largest > 0.0 {
        volume / largest
    } else {
        0.0
    }
}

#[inline]
pub fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
pub fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit cube's corners scaled by `s`, shifted, and its node 6 moved by `d`.
    fn distorted(d: [f64; 3]) -> Nodes {
        let mut x = [[0.0; 3]; 8];
        for (i, n) in NATURAL.iter().enumerate() {
            x[i] = [
                0.5 * (n[0] + 1.0) * 2.0 + 0.3,
                0.5 * (n[1] + 1.0) * 1.5 - 0.2,
                0.5 * (n[2] + 1.0) * 0.7,
            ];
        }
        for c in 0..3 {
            x[6][c] += d[c];
        }
        x[1][2] += 0.1;
        x
    }

    #[test]
    fn uniform_gradient_is_exact_for_linear_fields() {
        let x = distorted([0.3, -0.2, 0.25]);
        let g = geometry(&x);
        assert!(g.volume > 0.0 && g.min_jacobian_ratio > 0.0);
        for i in 0..3 {
            let s: f64 = (0..8).map(|n| g.b[n][i]).sum();
            assert!(s.abs() < 1e-13, "sum_I b_iI = {s}");
            for j in 0..3 {
                let s: f64 = (0..8).map(|n| g.b[n][i] * x[n][j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((s - want).abs() < 1e-13, "sum b_{i}I x_{j}I = {s}");
            }
        }
        let gamma = hourglass_shapes(&x, &g.b);
        for row in gamma {
            for j in 0..3 {
                let s: f64 = (0..8).map(|n| row[n] * x[n][j]).sum();
                assert!(s.abs() < 1e-13, "gamma . x_{j} = {s}");
            }
        }
    }

    #[test]
    fn volume_of_a_box_and_an_inverted_element() {
        let x = distorted([0.0; 3]);
        let mut box_x = x;
        box_x[1][2] -= 0.1;
        let g = geometry(&box_x);
        assert!((g.volume - 2.0 * 1.5 * 0.7).abs() < 1e-12);
        assert!((g.min_jacobian_ratio - 1.0).abs() < 1e-12);
        // The length for the step: 2 x 1.5 x 0.7 over the largest face, 2 x 1.5.
        assert!((characteristic_length(&box_x, g.volume) - 0.7).abs() < 1e-12);
        // Nodes 6 and 7 swapped: the top face a bow tie, folded at its corners.
        let mut bad = box_x;
        bad.swap(6, 7);
        assert!(geometry(&bad).min_jacobian_ratio <= 0.0);
        // A mirror image: negative volume.
        let mirror = box_x.map(|p| [-p[0], p[1], p[2]]);
        assert!(geometry(&mirror).volume < 0.0 && geometry(&mirror).min_jacobian_ratio < 0.0);
    }

    #[test]
    fn faces_point_outwards() {
        let x = distorted([0.0; 3]);
        let c: [f64; 3] = std::array::from_fn(|k| x.iter().map(|p| p[k]).sum::<f64>() / 8.0);
        for f in FACES {
            let p = [x[f[0]], x[f[1]], x[f[2]], x[f[3]]];
            let a = face_area_vector(p);
            let m: [f64; 3] = std::array::from_fn(|k| p.iter().map(|q| q[k]).sum::<f64>() / 4.0);
            assert!(dot(a, sub(m, c)) > 0.0, "face {f:?} points inwards");
        }
    }
}
