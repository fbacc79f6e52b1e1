//! Hexahedral meshes: structured meshes of a box and of a spherical shell (a cubed sphere),
//! the check that no element is inverted, and the exterior faces.

use super::hex::{self, Nodes, FACES};
use std::collections::HashMap;

/// Nodes and 8-node elements (node order as `hex`), m.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HexMesh {
    pub nodes: Vec<[f64; 3]>,
    pub elements: Vec<[u32; 8]>,
}

/// A mesh that cannot be used, with the element that shows it.
#[derive(Debug, Clone, PartialEq)]
pub enum MeshError {
    /// No element at all.
    Empty,
    /// An element names a node the mesh does not have.
    MissingNode { element: usize, node: u32 },
    /// An element's Jacobian is zero or negative somewhere (ratio: the smallest det J at
    /// its Gauss points over the mean).
    Inverted { element: usize, ratio: f64 },
}

impl std::fmt::Display for MeshError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MeshError::Empty => write!(f, "the mesh has no hexahedral element"),
            MeshError::MissingNode { element, node } => {
                write!(
                    f,
                    "element {element} names node {node}, which the mesh does not have"
                )
            }
            MeshError::Inverted { element, ratio } => write!(
                f,
                "element {element} is inverted or degenerate (smallest det J over its mean \
                 {ratio:.3}; the node order must follow docs/theory.md section 15)"
            ),
        }
    }
}

impl std::error::Error for MeshError {}

impl HexMesh {
    /// The coordinates of element `e`'s nodes.
    #[inline]
    pub fn element_nodes(&self, e: usize) -> Nodes {
        let c = &self.elements[e];
        std::array::from_fn(|k| self.nodes[c[k] as usize])
    }

    /// Every element valid: its nodes exist and its Jacobian is positive at every Gauss
    /// point.
    pub fn check(&self) -> Result<(), MeshError> {
        if self.elements.is_empty() {
            return Err(MeshError::Empty);
        }
        for (e, c) in self.elements.iter().enumerate() {
            if let Some(&node) = c.iter().find(|&&n| n as usize >= self.nodes.len()) {
                return Err(MeshError::MissingNode { element: e, node });
            }
            let g = hex::geometry(&self.element_nodes(e));
            let valid = g.min_jacobian_ratio > 0.0 && g.volume > 0.0;
            if !valid {
                return Err(MeshError::Inverted {
                    element: e,
                    ratio: g.min_jacobian_ratio,
                });
            }
        }
        Ok(())
    }

    /// A box from `min` to `max` (m) with `n` elements along each axis.
    pub fn block(min: [f64; 3], max: [f64; 3], n: [usize; 3]) -> HexMesh {
        let [nx, ny, nz] = n.map(|k| k.max(1));
        let id = |i: usize, j: usize, k: usize| (i + (nx + 1) * (j + (ny + 1) * k)) as u32;
        let mut nodes = Vec::with_capacity((nx + 1) * (ny + 1) * (nz + 1));
        for k in 0..=nz {
            for j in 0..=ny {
                for i in 0..=nx {
                    let t = [
                        i as f64 / nx as f64,
                        j as f64 / ny as f64,
                        k as f64 / nz as f64,
                    ];
                    nodes.push(std::array::from_fn(|a| min[a] + (max[a] - min[a]) * t[a]));
                }
            }
        }
        let mut elements = Vec::with_capacity(nx * ny * nz);
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    elements.push([
                        id(i, j, k),
                        id(i + 1, j, k),
                        id(i + 1, j + 1, k),
                        id(i, j + 1, k),
                        id(i, j, k + 1),
                        id(i + 1, j, k + 1),
                        id(i + 1, j + 1, k + 1),
                        id(i, j + 1, k + 1),
                    ]);
                }
            }
        }
        HexMesh { nodes, elements }
    }

    /// A box from `min` to `max` with elements of edge at most `size` (m).
    pub fn block_of_size(min: [f64; 3], max: [f64; 3], size: f64) -> HexMesh {
        let n = std::array::from_fn(|a| ((max[a] - min[a]) / size - 1e-9).ceil().max(1.0) as usize);
        HexMesh::block(min, max, n)
    }

    /// A spherical shell of centre `centre`, inner and outer radius (m), `layers` elements
    /// through the wall and `per_edge` elements along each edge of the six faces of a
    /// cubed sphere (6 per_edge^2 layers elements). The faces are mapped equiangularly
    /// (the cube face's coordinate t to tan(pi t / 4)), so the elements of a face are
    /// nearly equal and none is degenerate; the nodes of the faces' shared edges and
    /// corners are one node each.
    pub fn spherical_shell(
        centre: [f64; 3],
        r_inner: f64,
        r_outer: f64,
        layers: usize,
        per_edge: usize,
    ) -> HexMesh {
        let n = per_edge.max(1);
        let layers = layers.max(1);
        // A node is its integer point on the cube's surface, [0, n]^3, and its layer.
        let mut index: HashMap<([usize; 3], usize), u32> = HashMap::new();
        let mut nodes = Vec::new();
        let mut node = |p: [usize; 3], layer: usize, nodes: &mut Vec<[f64; 3]>| -> u32 {
            *index.entry((p, layer)).or_insert_with(|| {
                let d: [f64; 3] = std::array::from_fn(|a| {
                    let t = -1.0 + 2.0 * p[a] as f64 / n as f64;
                    (std::f64::consts::FRAC_PI_4 * t).tan()
                });
                let len = hex::norm(d);
                let r = r_inner + (r_outer - r_inner) * layer as f64 / layers as f64;
                nodes.push(std::array::from_fn(|a| centre[a] + r * d[a] / len));
                (nodes.len() - 1) as u32
            })
        };
        let mut elements = Vec::with_capacity(6 * n * n * layers);
        for axis in 0..3 {
            for side in [0, n] {
                let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                let point = |i: usize, j: usize| {
                    let mut p = [0usize; 3];
                    p[axis] = side;
                    p[u] = i;
                    p[v] = j;
                    p
                };
                for k in 0..layers {
                    for j in 0..n {
                        for i in 0..n {
                            let quad = [
                                point(i, j),
                                point(i + 1, j),
                                point(i + 1, j + 1),
                                point(i, j + 1),
                            ];
                            let mut c = [0u32; 8];
                            for (q, p) in quad.iter().enumerate() {
                                c[q] = node(*p, k, &mut nodes);
                                c[q + 4] = node(*p, k + 1, &mut nodes);
                            }
                            elements.push(c);
                        }
                    }
                }
            }
        }
        let mut mesh = HexMesh { nodes, elements };
        mesh.orient();
        mesh
    }

    /// The structured mesh of a scenario shape: a `box` with elements of edge at most
    /// `size`, a `shell` with `layers` elements through its wall and faces of about
    /// `size` along its mid-surface, a `cylinder` as an O-grid of edge about `size`
    /// (`fe::cylinder`); None for other shapes.
    pub fn of_shape(shape: &crate::geometry::Shape, layers: usize, size: f64) -> Option<HexMesh> {
        use crate::geometry::Shape;
        match shape {
            Shape::Box { min, max } if min.len() == 3 => Some(HexMesh::block_of_size(
                [min[0], min[1], min[2]],
                [max[0], max[1], max[2]],
                size,
            )),
            Shape::Shell {
                center,
                outer_radius,
                thickness,
            } if center.len() == 3 => {
                let r_mid = outer_radius - 0.5 * thickness;
                let per_edge = (std::f64::consts::FRAC_PI_2 * r_mid / size)
                    .round()
                    .max(1.0) as usize;
                Some(HexMesh::spherical_shell(
                    [center[0], center[1], center[2]],
                    outer_radius - thickness,
                    *outer_radius,
                    layers,
                    per_edge,
                ))
            }
            Shape::Cylinder {
                base,
                axis,
                radius,
                length,
            } if base.len() == 3 && axis.len() == 3 => Some(HexMesh::cylinder(
                [base[0], base[1], base[2]],
                [axis[0], axis[1], axis[2]],
                *radius,
                *length,
                size,
            )),
            _ => None,
        }
    }

    /// Keeps the elements whose centroid lies on the side of the plane (`point`, `normal`)
    /// that the normal points to, and the nodes they use (renumbered in their order). A
    /// symmetry plane's cut: where the mesh has element faces on the plane, the cut is exact.
    pub fn cut(&mut self, point: [f64; 3], normal: [f64; 3]) {
        let side = |p: [f64; 3]| hex::dot(hex::sub(p, point), normal);
        let keep: Vec<[u32; 8]> = self
            .elements
            .iter()
            .copied()
            .filter(|c| {
                let centre: [f64; 3] = std::array::from_fn(|a| {
                    c.iter().map(|&n| self.nodes[n as usize][a]).sum::<f64>() / 8.0
                });
                side(centre) > 0.0
            })
            .collect();
        let mut map = vec![u32::MAX; self.nodes.len()];
        let mut nodes = Vec::new();
        let mut elements = Vec::with_capacity(keep.len());
        for c in keep {
            elements.push(c.map(|n| {
                if map[n as usize] == u32::MAX {
                    map[n as usize] = nodes.len() as u32;
                    nodes.push(self.nodes[n as usize]);
                }
                map[n as usize]
            }));
        }
        self.nodes = nodes;
        self.elements = elements;
    }

    /// Reorders every element of negative volume (a mirror image of the node order) into
    /// the positive order.
    pub fn orient(&mut self) {
        for e in 0..self.elements.len() {
            if hex::geometry(&self.element_nodes(e)).volume < 0.0 {
                let c = self.elements[e];
                self.elements[e] = [c[0], c[3], c[2], c[1], c[4], c[7], c[6], c[5]];
            }
        }
    }

    /// The exterior faces of the elements `alive` says are there (all when empty): the
    /// faces that belong to one of them only, as (element, local face), in element order.
    pub fn exterior_faces(&self, alive: &[bool]) -> Vec<(u32, u8)> {
        let mut count: HashMap<[u32; 4], u32> = HashMap::new();
        let live = |e: usize| alive.is_empty() || alive[e];
        let key = |e: usize, f: usize| {
            let c = &self.elements[e];
            let mut k = FACES[f].map(|l| c[l]);
            k.sort_unstable();
            k
        };
        for e in (0..self.elements.len()).filter(|&e| live(e)) {
            for f in 0..6 {
                *count.entry(key(e, f)).or_insert(0) += 1;
            }
        }
        let mut out = Vec::new();
        for e in (0..self.elements.len()).filter(|&e| live(e)) {
            for f in 0..6 {
                if count[&key(e, f)] == 1 {
                    out.push((e as u32, f as u8));
                }
            }
        }
        out
    }

    /// The total volume, m^3.
    pub fn volume(&self) -> f64 {
        (0..self.elements.len())
            .map(|e| hex::geometry(&self.element_nodes(e)).volume)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_has_its_volume_and_faces() {
        let m = HexMesh::block([0.0; 3], [2.0, 1.0, 0.5], [4, 2, 1]);
        m.check().unwrap();
        assert_eq!(m.elements.len(), 8);
        assert_eq!(m.nodes.len(), 5 * 3 * 2);
        assert!((m.volume() - 1.0).abs() < 1e-12);
        // The surface of a 4 x 2 x 1 block: 2 (4 x 2) + 2 (4 x 1) + 2 (2 x 1) faces.
        assert_eq!(m.exterior_faces(&[]).len(), 16 + 8 + 4);
    }

    #[test]
    fn cubed_sphere_shell_is_valid_and_has_the_shell_volume() {
        let (ri, ro) = (0.096, 0.1);
        let m = HexMesh::spherical_shell([0.1, 0.0, -0.2], ri, ro, 2, 8);
        m.check().unwrap();
        assert_eq!(m.elements.len(), 6 * 8 * 8 * 2);
        // 6 n^2 + 2 (cube surface nodes) per radial level, 3 levels.
        assert_eq!(m.nodes.len(), (6 * 64 + 2) * 3);
        let exact = 4.0 / 3.0 * std::f64::consts::PI * (ro * ro * ro - ri * ri * ri);
        // Flat-faced elements inscribed in the sphere: a little under the exact volume.
        let v = m.volume();
        assert!(v < exact && v > 0.98 * exact, "{v} vs {exact}");
        // The exterior: the inner and the outer surface.
        assert_eq!(m.exterior_faces(&[]).len(), 2 * 6 * 64);
    }

    #[test]
    fn inverted_element_is_named() {
        let mut m = HexMesh::block([0.0; 3], [1.0; 3], [2, 1, 1]);
        let c = m.elements[1];
        m.elements[1] = [c[0], c[3], c[2], c[1], c[4], c[7], c[6], c[5]];
        match m.check() {
            Err(MeshError::Inverted { element: 1, .. }) => {}
            other => panic!("{other:?}"),
        }
        m.elements[0][3] = 99;
        assert!(matches!(
            m.check(),
            Err(MeshError::MissingNode {
                element: 0,
                node: 99
            })
        ));
    }
}
