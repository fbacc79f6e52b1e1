//! Symmetry planes through mirrored ghost particles (SCENARIO.md `[[symmetry_planes]]`,
//! DESIGN.md: ghosts sit after the owned particles).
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
//! artificial stress R_j) are mirrored the same way (`mirror_matrices`). The ghosts live only
//! during a rate evaluation: `Simulation::evaluate` removes them when it is done, so every
//! other part of the code sees the owned particles only.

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

/// The planes and the ghosts of the current evaluation.
#[derive(Debug, Clone, Default)]
pub struct Symmetry<const D: usize> {
    pub planes: Vec<Plane<D>>,
    /// Per ghost (index n_owned + g): the owned particle it images.
    source: Vec<u32>,
    /// Per ghost: the combined reflection that maps its source onto it.
    map: Vec<Matrix<D>>,
}

impl<const D: usize> Symmetry<D> {
    pub fn new(planes: Vec<Plane<D>>) -> Self {
        Symmetry {
            planes,
            source: Vec::new(),
            map: Vec::new(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.planes.is_empty()
    }

    /// Number of ghosts of the current evaluation.
    pub fn ghosts(&self) -> usize {
        self.source.len()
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

    /// Forget the ghosts of the last evaluation (the caller truncates the particles).
    pub fn clear(&mut self) {
        self.source.clear();
        self.map.clear();
    }

    /// Append the ghosts of every particle within `range` of a plane (owned particles and,
    /// plane after plane, the ghosts before). `p` holds exactly `n_owned` particles.
    pub fn fill(&mut self, p: &mut Particles<D>, n_owned: usize, range: f64) {
        debug_assert_eq!(p.len(), n_owned);
        self.clear();
        // By index, a copy of one plane at a time (a clone of the list allocated every step).
        for k in 0..self.planes.len() {
            let pl = self.planes[k];
            self.mirror_across(p, n_owned, range, &pl, |_, _| true);
        }
    }

    /// Append the mirror image across `pl` of every particle (owned or ghost) within
    /// `range` of it for which `keep(p, i)` holds.
    pub fn mirror_across(
        &mut self,
        p: &mut Particles<D>,
        n_owned: usize,
        range: f64,
        pl: &Plane<D>,
        keep: impl Fn(&Particles<D>, usize) -> bool,
    ) {
        let r = pl.reflection();
        let current = p.len();
        for i in 0..current {
            let d = pl.distance(&p.x[i]);
            if d < range && d >= 0.0 && keep(p, i) {
                let (src, prev) = if i < n_owned {
                    (i as u32, crate::math::identity::<D>())
                } else {
                    (self.source[i - n_owned], self.map[i - n_owned])
                };
                // The image of a ghost is its source mapped by r * prev; mirroring
                // particle i (already mapped by prev) by r gives the same thing.
                p.push_image(i, &r, &pl.point);
                self.source.push(src);
                self.map.push(mat_mul(&r, &prev));
            }
        }
    }

    /// Copy the scalars that change between `fill` and pass 2 (density after summation,
    /// pressure and sound speed after the EOS) from each ghost's source.
    pub fn sync_scalars(&self, p: &mut Particles<D>, n_owned: usize) {
        for (g, &s) in self.source.iter().enumerate() {
            let (i, s) = (n_owned + g, s as usize);
            p.rho[i] = p.rho[s];
            p.pressure[i] = p.pressure[s];
            p.sound_speed[i] = p.sound_speed[s];
            p.damage[i] = p.damage[s];
        }
    }

    /// Extend a per-owned-particle tensor field to the ghosts: M' = R M R^T.
    pub fn mirror_matrices(&self, m: &mut Vec<Matrix<D>>, n_owned: usize) {
        m.truncate(n_owned);
        for (g, &s) in self.source.iter().enumerate() {
            let r = &self.map[g];
            let src = m[s as usize];
            let mut out = [[0.0; D]; D];
            for a in 0..D {
                for b in 0..D {
                    let mut t = 0.0;
                    for c in 0..D {
                        for d in 0..D {
                            t += r[a][c] * src[c][d] * r[b][d];
                        }
                    }
                    out[a][b] = t;
                }
            }
            m.push(out);
        }
    }

    /// As `mirror_matrices`, for a symmetric field kept as [xx, yy, zz, xy, yz, zx] (the
    /// gradient correction): mirrored as the stress is (`particles::rotate_sym6`).
    pub fn mirror_symmetric(&self, m: &mut Vec<crate::math::Sym>, n_owned: usize) {
        m.truncate(n_owned);
        for (g, &s) in self.source.iter().enumerate() {
            let out = crate::particles::rotate_sym6(&m[s as usize], &self.map[g]);
            m.push(out);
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

fn mat_mul<const D: usize>(a: &Matrix<D>, b: &Matrix<D>) -> Matrix<D> {
    let mut m = [[0.0; D]; D];
    for i in 0..D {
        for j in 0..D {
            for k in 0..D {
                m[i][j] += a[i][k] * b[k][j];
            }
        }
    }
    m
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
        let mut sym = Symmetry::new(planes);
        // One particle near the corner, one near the x = 0 plane only, one far away.
        let mut p = particles_at(&[[0.05, 0.05], [0.05, 1.0], [1.0, 1.0]]);
        sym.fill(&mut p, 3, 0.2);
        // Corner particle: images across x, across y, and across both; the second: one.
        assert_eq!(sym.ghosts(), 4);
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
        let mut sym = Symmetry::new(vec![Plane::new(&[0.0, 0.0], &[1.0, 0.0])]);
        let mut p = particles_at(&[[0.05, 0.0]]);
        sym.fill(&mut p, 1, 0.2);
        let mut m = vec![[[2.0, 0.3], [0.3, 1.0]]];
        sym.mirror_matrices(&mut m, 1);
        assert_eq!(m.len(), 2);
        assert_eq!(m[1], [[2.0, -0.3], [-0.3, 1.0]]);
        // The upper-triangle form (the gradient correction's) gives the same image.
        let mut s = vec![crate::math::sym_of(&[[2.0, 0.3], [0.3, 1.0]])];
        sym.mirror_symmetric(&mut s, 1);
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
