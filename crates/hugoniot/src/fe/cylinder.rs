//! The structured hexahedral mesh of a solid cylinder: an O-grid.
//!
//! The cross-section is a square core of half-width r/2 with `n` x `n` quadrilaterals and
//! a ring of `m` layers of `4 n` quadrilaterals around it. A ring node on layer l of the
//! radial line s lies on the straight segment from the core's boundary node s to the
//! circle's node s, at the fraction l/m; the circle's nodes are equally spaced in angle, at
//! -pi/4 + (pi/2) s/n, so that the square's corners meet the circle at 45 degrees. Every
//! quadrilateral is convex (the core's corners, at r/sqrt(2), lie inside the circle), so no
//! element is degenerate. The cross-section is extruded along the axis in equal layers.

use super::hex;
use super::mesh::HexMesh;

impl HexMesh {
    /// A solid cylinder of base centre `base` (m), axis direction `axis` (normalised here),
    /// `radius` and `length` (m), with elements of edge about `size` (m): at most `size`
    /// along the circumference and along the axis.
    pub fn cylinder(
        base: [f64; 3],
        axis: [f64; 3],
        radius: f64,
        length: f64,
        size: f64,
    ) -> HexMesh {
        let n = (std::f64::consts::FRAC_PI_2 * radius / size - 1e-9)
            .ceil()
            .max(1.0) as usize;
        let m = (0.5 * radius / size - 1e-9).ceil().max(1.0) as usize;
        let layers = (length / size - 1e-9).ceil().max(1.0) as usize;
        let section = Section::new(radius, n, m);
        // A right-handed frame (e1, e2, axis): counter-clockwise quadrilaterals in (e1, e2)
        // extrude to hexahedra of positive volume.
        let scale = |v: [f64; 3], f: f64| v.map(|x| x * f);
        let a = scale(axis, 1.0 / hex::norm(axis));
        let helper = if a[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let e1 = {
            let p = hex::sub(helper, scale(a, hex::dot(helper, a)));
            scale(p, 1.0 / hex::norm(p))
        };
        let e2 = hex::cross(a, e1);
        let per_level = section.points.len();
        let mut nodes = Vec::with_capacity(per_level * (layers + 1));
        for k in 0..=layers {
            let z = length * k as f64 / layers as f64;
            for p in &section.points {
                nodes.push(std::array::from_fn(|c| {
                    base[c] + p[0] * e1[c] + p[1] * e2[c] + z * a[c]
                }));
            }
        }
        let mut elements = Vec::with_capacity(section.quads.len() * layers);
        for k in 0..layers {
            let (lo, hi) = ((k * per_level) as u32, ((k + 1) * per_level) as u32);
            for q in &section.quads {
                elements.push([
                    lo + q[0],
                    lo + q[1],
                    lo + q[2],
                    lo + q[3],
                    hi + q[0],
                    hi + q[1],
                    hi + q[2],
                    hi + q[3],
                ]);
            }
        }
        let mut mesh = HexMesh { nodes, elements };
        mesh.orient();
        mesh
    }
}

/// The O-grid cross-section of a disc centred at the origin: its points and its
/// quadrilaterals (counter-clockwise).
struct Section {
    points: Vec<[f64; 2]>,
    quads: Vec<[u32; 4]>,
}

impl Section {
    /// `n` quadrilaterals along each side of the core, `m` layers in the ring.
    fn new(radius: f64, n: usize, m: usize) -> Section {
        let half = 0.5 * radius;
        let mut points = Vec::with_capacity((n + 1) * (n + 1) + 4 * n * m);
        // The core, (i, j) in [0, n]^2.
        let core = |i: usize, j: usize| (i + (n + 1) * j) as u32;
        for j in 0..=n {
            for i in 0..=n {
                let t = |k: usize| half * (-1.0 + 2.0 * k as f64 / n as f64);
                points.push([t(i), t(j)]);
            }
        }
        // The core's boundary node s (s in [0, 4n), counter-clockwise from the corner
        // (+half, -half)).
        let boundary = |s: usize| -> (usize, usize) {
            let s = s % (4 * n);
            match s / n {
                0 => (n, s),
                1 => (n - (s - n), n),
                2 => (0, n - (s - 2 * n)),
                _ => (s - 3 * n, 0),
            }
        };
        // The ring's node (s, l), l in [1, m]; l = 0 is the core's boundary node s.
        let first_ring = points.len();
        let ring = |s: usize, l: usize| -> u32 {
            let s = s % (4 * n);
            if l == 0 {
                let (i, j) = boundary(s);
                core(i, j)
            } else {
                (first_ring + (l - 1) + m * s) as u32
            }
        };
        for s in 0..4 * n {
            let (i, j) = boundary(s);
            let inner = points[core(i, j) as usize];
            let angle =
                -std::f64::consts::FRAC_PI_4 + std::f64::consts::FRAC_PI_2 * s as f64 / n as f64;
            let outer = [radius * angle.cos(), radius * angle.sin()];
            for l in 1..=m {
                let f = l as f64 / m as f64;
                points.push(std::array::from_fn(|c| {
                    inner[c] + f * (outer[c] - inner[c])
                }));
            }
        }
        let mut quads = Vec::with_capacity(n * n + 4 * n * m);
        for j in 0..n {
            for i in 0..n {
                quads.push([
                    core(i, j),
                    core(i + 1, j),
                    core(i + 1, j + 1),
                    core(i, j + 1),
                ]);
            }
        }
        // Outward along l, counter-clockwise along s: (s, l), (s, l+1), (s+1, l+1), (s+1, l)
        // is counter-clockwise.
        for s in 0..4 * n {
            for l in 0..m {
                quads.push([
                    ring(s, l),
                    ring(s, l + 1),
                    ring(s + 1, l + 1),
                    ring(s + 1, l),
                ]);
            }
        }
        Section { points, quads }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn o_grid_counts() {
        let s = Section::new(1.0, 3, 2);
        assert_eq!(s.points.len(), 16 + 24);
        assert_eq!(s.quads.len(), 9 + 24);
        // Counter-clockwise: positive signed area.
        for q in &s.quads {
            let p = q.map(|k| s.points[k as usize]);
            let area: f64 = (0..4)
                .map(|k| {
                    let (a, b) = (p[k], p[(k + 1) % 4]);
                    a[0] * b[1] - b[0] * a[1]
                })
                .sum();
            assert!(area > 0.0, "{q:?}");
        }
    }
}
