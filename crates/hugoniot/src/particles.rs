//! The particle state, a structure of arrays. Owned particles come first; a later ghost
//! range (symmetry planes, periodic boundaries, MPI halos) sits after them.

use crate::math::Vector;

/// Persistent per-particle state (SI units). Stress is always a symmetric 3x3 tensor,
/// stored as [xx, yy, zz, xy, yz, zx], whatever the dimension.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles<const D: usize> {
    /// Position, m.
    pub x: Vec<Vector<D>>,
    /// Velocity, m/s.
    pub v: Vec<Vector<D>>,
    /// Mass, kg (per unit length^(3-D) in 1D and 2D).
    pub mass: Vec<f64>,
    /// Density, kg/m^3.
    pub rho: Vec<f64>,
    /// Specific internal energy, J/kg.
    pub e: Vec<f64>,
    /// Smoothing length, m.
    pub h: Vec<f64>,
    /// Initial smoothing length h0 = h_factor * spacing, m.
    pub h0: Vec<f64>,
    /// Pressure from the EOS at (rho, e), Pa.
    pub pressure: Vec<f64>,
    /// Sound speed, m/s.
    pub sound_speed: Vec<f64>,
    /// Deviatoric stress S, Pa (zero for hydrodynamic materials).
    pub stress_dev: Vec<[f64; 6]>,
    /// Temperature, K.
    pub temperature: Vec<f64>,
    /// Accumulated equivalent plastic strain.
    pub plastic_strain: Vec<f64>,
    /// Equivalent plastic strain rate of the last step, 1/s.
    pub plastic_strain_rate: Vec<f64>,
    /// 0 intact, 1 failed.
    pub damage: Vec<f64>,
    /// Index into the scenario's materials.
    pub material: Vec<u16>,
    /// Index into the scenario's bodies.
    pub body: Vec<u16>,
    /// Position at t = 0 (probes pick their particle by it).
    pub x_initial: Vec<Vector<D>>,
    /// Artificial-viscosity coefficient alpha_i of the viscosity switch (empty when the
    /// scenario has no switch: every pair then uses the scenario's alpha).
    pub av_alpha: Vec<f64>,
}

impl<const D: usize> Particles<D> {
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Write or read every field (checkpoints; see `checkpoint`).
    pub fn transfer(&mut self, c: &mut impl crate::checkpoint::Codec) {
        c.vec(&mut self.x);
        c.vec(&mut self.v);
        c.vec(&mut self.mass);
        c.vec(&mut self.rho);
        c.vec(&mut self.e);
        c.vec(&mut self.h);
        c.vec(&mut self.h0);
        c.vec(&mut self.pressure);
        c.vec(&mut self.sound_speed);
        c.vec(&mut self.stress_dev);
        c.vec(&mut self.temperature);
        c.vec(&mut self.plastic_strain);
        c.vec(&mut self.plastic_strain_rate);
        c.vec(&mut self.damage);
        c.vec(&mut self.material);
        c.vec(&mut self.body);
        c.vec(&mut self.x_initial);
        c.vec(&mut self.av_alpha);
    }

    /// Drop every particle from index `n` on (the ghost range).
    pub fn truncate(&mut self, n: usize) {
        self.x.truncate(n);
        self.v.truncate(n);
        self.mass.truncate(n);
        self.rho.truncate(n);
        self.e.truncate(n);
        self.h.truncate(n);
        self.h0.truncate(n);
        self.pressure.truncate(n);
        self.sound_speed.truncate(n);
        self.stress_dev.truncate(n);
        self.temperature.truncate(n);
        self.plastic_strain.truncate(n);
        self.plastic_strain_rate.truncate(n);
        self.damage.truncate(n);
        self.material.truncate(n);
        self.body.truncate(n);
        self.x_initial.truncate(n);
        self.av_alpha.truncate(n);
    }

    /// Append a copy of particle `i` with position, velocity and tensors mapped by the
    /// orthogonal matrix `r` about the point `origin` (x' = origin + r (x - origin),
    /// v' = r v, S' = r S r^T): a mirror image for a symmetry plane.
    pub fn push_image(&mut self, i: usize, r: &[[f64; D]; D], origin: &Vector<D>) {
        let map = |a: &Vector<D>| -> Vector<D> {
            let d = crate::math::sub(a, origin);
            let rd = crate::math::mat_vec(r, &d);
            std::array::from_fn(|k| origin[k] + rd[k])
        };
        let x = map(&self.x[i]);
        let x0 = map(&self.x_initial[i]);
        let v = crate::math::mat_vec(r, &self.v[i]);
        let s = rotate_sym6(&self.stress_dev[i], r);
        self.x.push(x);
        self.x_initial.push(x0);
        self.v.push(v);
        self.stress_dev.push(s);
        self.mass.push(self.mass[i]);
        self.rho.push(self.rho[i]);
        self.e.push(self.e[i]);
        self.h.push(self.h[i]);
        self.h0.push(self.h0[i]);
        self.pressure.push(self.pressure[i]);
        self.sound_speed.push(self.sound_speed[i]);
        self.temperature.push(self.temperature[i]);
        self.plastic_strain.push(self.plastic_strain[i]);
        self.plastic_strain_rate.push(self.plastic_strain_rate[i]);
        self.damage.push(self.damage[i]);
        self.material.push(self.material[i]);
        self.body.push(self.body[i]);
        if !self.av_alpha.is_empty() {
            self.av_alpha.push(self.av_alpha[i]);
        }
    }
}

/// r S r^T for a symmetric 3x3 tensor stored as [xx, yy, zz, xy, yz, zx] and a D x D
/// orthogonal r (identity in the components beyond D).
pub fn rotate_sym6<const D: usize>(s: &[f64; 6], r: &[[f64; D]; D]) -> [f64; 6] {
    let m = crate::math::sym_matrix::<3>(s);
    let mut q = [[0.0; 3]; 3];
    for a in 0..3 {
        q[a][a] = 1.0;
    }
    for a in 0..D {
        for b in 0..D {
            q[a][b] = r[a][b];
        }
    }
    let mut out = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            let mut t = 0.0;
            for c in 0..3 {
                for d in 0..3 {
                    t += q[a][c] * m[c][d] * q[b][d];
                }
            }
            out[a][b] = t;
        }
    }
    [
        out[0][0], out[1][1], out[2][2], out[0][1], out[1][2], out[2][0],
    ]
}

/// S:S of a symmetric tensor stored as [xx, yy, zz, xy, yz, zx].
#[inline]
pub fn double_dot(s: &[f64; 6]) -> f64 {
    s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])
}

/// Von Mises equivalent stress sqrt(3/2 S:S) of a deviatoric tensor [xx, yy, zz, xy, yz, zx].
pub fn von_mises(s: &[f64; 6]) -> f64 {
    (1.5 * double_dot(s)).sqrt()
}
