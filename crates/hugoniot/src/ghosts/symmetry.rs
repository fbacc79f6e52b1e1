//! Symmetry planes through mirrored ghost particles (docs/scenario.md `[[symmetry_planes]]`,
//! docs/developer-guide.md: ghosts sit after the owned particles).
//!
//! Before each rate evaluation every owned particle within the kernel support of a plane
//! is mirrored across it: x' = x - 2 ((x - P) . n) n, v' = R v, S' = R S R^T with
//! R = I - 2 n n^T; scalars (mass, density, energy, h, ...) are copied. Planes are taken in
//! order, and each mirrors the ghosts of the planes before it as well, so two planes give
//! the corner images a quarter model needs. The SPH sums then see a complete neighbourhood
//! at the plane, as if the mirrored half existed: the normal velocity and the shear stress
//! across the plane vanish by symmetry, the normal stress is carried in full.
//!
//! Pass-1 results that pass 2 reads from a neighbour (the gradient correction L_j and the
//! artificial stress R_j) are mirrored the same way (`GhostRange::mirror_matrices`). The
//! ghosts live only during a rate evaluation: `Simulation::evaluate` removes them when it is
//! done, so every other part of the code sees the owned particles only.

use super::{GhostRange, GhostSource};
use crate::math::{dot, Matrix, Vector};
use crate::particles::Particles;

/// One plane: a point on it and the unit normal into the modelled half.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane<const D: usize> {
    pub point: Vector<D>,
    pub normal: Vector<D>,
}

impl<const D: usize> Plane<D> {
    /// From scenario vectors (`normal` is normalised; it is non-zero by validation).
    pub fn new(point: &[f64], normal: &[f64]) -> Self {
        let len = normal.iter().map(|x| x * x).sum::<f64>().sqrt();
        Plane {
            point: std::array::from_fn(|k| point[k]),
            normal: std::array::from_fn(|k| normal[k] / len),
        }
    }

    /// Signed distance of `x` from the plane (positive on the modelled side).
    #[inline]
    pub fn distance(&self, x: &Vector<D>) -> f64 {
        let mut d = 0.0;
        for k in 0..D {
            d += (x[k] - self.point[k]) * self.normal[k];
        }
        d
    }

    /// The reflection R = I - 2 n n^T.
    pub fn reflection(&self) -> Matrix<D> {
        let mut r = crate::math::identity::<D>();
        for a in 0..D {
            for b in 0..D {
                r[a][b] -= 2.0 * self.normal[a] * self.normal[b];
            }
        }
        r
    }

    /// A particle on the far side is reflected back: position mirrored, and its velocity
    /// towards the far side reversed.
    pub fn fold_back(&self, p: &mut Particles<D>, i: usize) {
        if self.distance(&p.x[i]) < 0.0 {
            p.x[i] = self.mirror_point(&p.x[i]);
            let vn = dot(&p.v[i], &self.normal);
            if vn < 0.0 {
                for k in 0..D {
                    p.v[i][k] -= 2.0 * vn * self.normal[k];
                }
            }
        }
    }

    /// The mirror image of a point.
    #[inline]
    pub fn mirror_point(&self, x: &Vector<D>) -> Vector<D> {
        let d = self.distance(x);
        std::array::from_fn(|k| x[k] - 2.0 * d * self.normal[k])
    }
}

/// The symmetry planes: a ghost source (`GhostSource`) that mirrors, plane after plane,
/// every particle within the kernel support of a plane, ghosts of the planes before
/// included.
#[derive(Debug, Clone, Default)]
pub struct Symmetry<const D: usize> {
    pub planes: Vec<Plane<D>>,
}

impl<const D: usize> Symmetry<D> {
    pub fn new(planes: Vec<Plane<D>>) -> Self {
        Symmetry { planes }
    }

    pub fn is_empty(&self) -> bool {
        self.planes.is_empty()
    }

    /// Owned particles that crossed a plane are reflected back (position and velocity):
    /// the mirror forces keep them on their side, this catches the rare one that still
    /// crosses in a violent step.
    pub fn fold_back(&self, p: &mut Particles<D>, n_owned: usize) {
        for pl in &self.planes {
            for i in 0..n_owned {
                pl.fold_back(p, i);
            }
        }
    }

    /// Every image of `x` in the full model (x itself first), into `out` (cleared first):
    /// one per subset of the planes, applied in order. A quarter model (two planes) gives
    /// four. The wall gauge asks for the images of every particle in contact at every step,
    /// so it passes one buffer for all of them.
    pub fn images_into(&self, x: &Vector<D>, out: &mut Vec<Vector<D>>) {
        out.clear();
        out.push(*x);
        for pl in &self.planes {
            let k = out.len();
            for q in 0..k {
                let m = pl.mirror_point(&out[q]);
                out.push(m);
            }
        }
    }
}

impl<const D: usize> GhostSource<D> for Symmetry<D> {
    fn is_active(&self) -> bool {
        !self.is_empty()
    }

    /// Fold back what crossed any plane, then mirror across each plane in order (each
    /// plane mirrors the ghosts of the planes before as well).
    fn fill(&self, p: &mut Particles<D>, n_owned: usize, range: f64, ghosts: &mut GhostRange<D>) {
        debug_assert_eq!(p.len(), n_owned);
        self.fold_back(p, n_owned);
        for pl in &self.planes {
            ghosts.mirror_across(p, n_owned, range, pl, |_, _| true);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn particles_at(xs: &[[f64; 2]]) -> Particles<2> {
        let mut p = Particles::<2>::default();
        for x in xs {
            p.x.push(*x);
            p.x_initial.push(*x);
            p.v.push([1.0, 2.0]);
            p.mass.push(1.0);
            p.rho.push(1000.0);
            p.e.push(0.0);
            p.h.push(0.1);
            p.h0.push(0.1);
            p.pressure.push(5.0);
            p.sound_speed.push(1.0);
            p.stress_dev.push([1.0, -1.0, 0.0, 0.5, 0.0, 0.0]);
            p.temperature.push(293.0);
            p.plastic_strain.push(0.0);
            p.plastic_strain_rate.push(0.0);
            p.damage.push(0.0);
            p.material.push(0);
            p.body.push(0);
        }
        p
    }

    #[test]
    fn two_planes_give_edge_and_corner_images() {
        let planes = vec![
            Plane::new(&[0.0, 0.0], &[1.0, 0.0]),
            Plane::new(&[0.0, 0.0], &[0.0, 1.0]),
        ];
        let sym = Symmetry::new(planes);
        let mut ghosts = GhostRange::default();
        // One particle near the corner, one near the x = 0 plane only, one far away.
        let mut p = particles_at(&[[0.05, 0.05], [0.05, 1.0], [1.0, 1.0]]);
        sym.fill(&mut p, 3, 0.2, &mut ghosts);
        // Corner particle: images across x, across y, and across both; the second: one.
        assert_eq!(ghosts.len(), 4);
        let xs: Vec<_> = p.x[3..].to_vec();
        assert!(xs.contains(&[-0.05, 0.05]));
        assert!(xs.contains(&[-0.05, 1.0]));
        assert!(xs.contains(&[0.05, -0.05]));
        assert!(xs.contains(&[-0.05, -0.05]));
        // Velocities mirror: across x = 0 the x component flips.
        let k = p.x.iter().position(|x| *x == [-0.05, 1.0]).unwrap();
        assert_eq!(p.v[k], [-1.0, 2.0]);
        // The corner image has both flipped, and its shear stress is that of the source
        // (two flips), while a single flip changes the sign of xy.
        let c = p.x.iter().position(|x| *x == [-0.05, -0.05]).unwrap();
        assert_eq!(p.v[c], [-1.0, -2.0]);
        assert!((p.stress_dev[c][3] - 0.5).abs() < 1e-15);
        assert!((p.stress_dev[k][3] + 0.5).abs() < 1e-15);
        let mut images = Vec::new();
        sym.images_into(&[0.05, 0.05], &mut images);
        assert_eq!(images.len(), 4);
        // Removing the ghosts restores the owned particles.
        p.truncate(3);
        assert_eq!(p.len(), 3);
    }

    #[test]
    fn mirrored_matrices_follow_the_reflection() {
        let sym = Symmetry::new(vec![Plane::new(&[0.0, 0.0], &[1.0, 0.0])]);
        let mut ghosts = GhostRange::default();
        let mut p = particles_at(&[[0.05, 0.0]]);
        sym.fill(&mut p, 1, 0.2, &mut ghosts);
        let mut m = vec![[[2.0, 0.3], [0.3, 1.0]]];
        ghosts.mirror_matrices(&mut m, 1);
        assert_eq!(m.len(), 2);
        assert_eq!(m[1], [[2.0, -0.3], [-0.3, 1.0]]);
        // The upper-triangle form (the gradient correction's) gives the same image.
        let mut s = vec![crate::math::sym_of(&[[2.0, 0.3], [0.3, 1.0]])];
        ghosts.mirror_symmetric(&mut s, 1);
        assert_eq!(s.len(), 2);
        assert_eq!(crate::math::sym_matrix::<2>(&s[1]), m[1]);
    }

    #[test]
    fn crossed_particles_are_folded_back() {
        let sym = Symmetry::new(vec![Plane::new(&[0.0, 0.0], &[1.0, 0.0])]);
        let mut p = particles_at(&[[-0.01, 0.3]]);
        p.v[0] = [-3.0, 1.0];
        sym.fold_back(&mut p, 1);
        assert_eq!(p.x[0], [0.01, 0.3]);
        assert_eq!(p.v[0], [3.0, 1.0]);
    }
}
