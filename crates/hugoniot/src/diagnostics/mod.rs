//! Energies, probes, profiles and the figures a summary reports.

pub mod hel;
pub mod plateau;
pub mod probes;
pub mod sampling;
pub mod shock;
pub mod wall_gauge;

use crate::material::Material;
use crate::math::Vector;
use crate::particles::Particles;
use rayon::prelude::*;

/// Global sums over the owned particles (docs/theory.md section 11), SI units.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Energies {
    /// sum 1/2 m v^2, J (per unit area in 1D, per unit length in 2D).
    pub kinetic: f64,
    /// sum m e, J.
    pub internal: f64,
    /// Elastic (shock) energy (seed 003 eq. 8); zero for hydrodynamic materials.
    pub elastic: f64,
    /// Work done by contact forces (walls), J.
    pub contact_work: f64,
    /// Work done against the hourglass forces of the FE bodies, J.
    pub hourglass: f64,
}

impl Energies {
    pub fn total(&self) -> f64 {
        self.kinetic + self.internal + self.contact_work + self.hourglass
    }
}

/// Kinetic, internal and elastic energy of the owned particles. The elastic (shock) energy
/// is the compression energy of seed 003 eq. 8 (`volumetric_elastic_energy`) plus the
/// deviatoric strain energy sum (m/rho) S:S/(4G) (docs/theory.md section 11); it is part of
/// the internal energy (the energy equation carries the work), so it is reported and not
/// added to the total.
pub fn energies<const D: usize>(p: &Particles<D>, materials: &[Material]) -> Energies {
    // Fixed chunking keeps the reduction order independent of the thread count.
    const CHUNK: usize = 4096;
    let parts: Vec<(f64, f64, f64)> = (0..p.len().div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let (mut k, mut u, mut el) = (0.0, 0.0, 0.0);
            for i in c * CHUNK..((c + 1) * CHUNK).min(p.len()) {
                k += 0.5 * p.mass[i] * crate::math::norm2(&p.v[i]);
                u += p.mass[i] * p.e[i];
                let mat = &materials[p.material[i] as usize];
                el += volumetric_elastic_energy(mat, p.mass[i], p.rho[i]);
                let g = mat.strength.shear_modulus();
                if g > 0.0 {
                    let ss = crate::particles::double_dot(&p.stress_dev[i]);
                    el += p.mass[i] / p.rho[i] * ss / (4.0 * g);
                }
            }
            (k, u, el)
        })
        .collect();
    let (kinetic, internal, elastic) = parts
        .into_iter()
        .fold((0.0, 0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1, a.2 + b.2));
    Energies {
        kinetic,
        internal,
        elastic,
        contact_work: 0.0,
        hourglass: 0.0,
    }
}

/// Seed 003 eq. 8: the energy stored in compressing a particle along the gamma0 = 0
/// Mie-Gruneisen curve p = rho0 c0^2 eta / (1 - s eta)^2, eta = 1 - rho0/rho:
///
///   (m / rho0) int_0^eta p d eta' = m c0^2 / s^2 [1/(1 - s eta) - 1 + ln(1 - s eta)]
///
/// (c0^2 eta^2 / 2 per unit mass for small eta). Compression only (eta > 0): it is the
/// shock energy the seed measures, and a particle that expanded past a tensile cutoff
/// stores nothing however far it expands. For a Mie-Gruneisen material with gamma0 != 0
/// it is the same integral of its reference curve; other equations of state give 0.
pub fn volumetric_elastic_energy(mat: &Material, mass: f64, rho: f64) -> f64 {
    match mat.eos {
        crate::eos::Eos::MieGruneisen(crate::eos::MieGruneisen { c0, s, .. }) => {
            let eta = 1.0 - mat.density / rho;
            if eta <= 0.0 {
                return 0.0;
            }
            if s == 0.0 {
                return 0.5 * mass * c0 * c0 * eta * eta;
            }
            let u = (1.0 - s * eta).max(1e-6);
            mass * c0 * c0 / (s * s) * (1.0 / u - 1.0 + u.ln())
        }
        _ => 0.0,
    }
}

/// Total momentum sum m v, kg m/s (per unit area/length below 3D).
pub fn momentum<const D: usize>(p: &Particles<D>) -> Vector<D> {
    let mut s = [0.0; D];
    for i in 0..p.len() {
        for k in 0..D {
            s[k] += p.mass[i] * p.v[i][k];
        }
    }
    s
}

/// (max pressure, its particle, min pressure, its particle).
pub fn pressure_extremes<const D: usize>(p: &Particles<D>) -> (f64, usize, f64, usize) {
    let mut r = (f64::NEG_INFINITY, 0, f64::INFINITY, 0);
    for (i, &q) in p.pressure.iter().enumerate() {
        if q > r.0 {
            r.0 = q;
            r.1 = i;
        }
        if q < r.2 {
            r.2 = q;
            r.3 = i;
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compression_energy_is_the_integral_of_the_reference_curve() {
        let mat = crate::material::library::lookup("gelatine").unwrap();
        let (rho0, c0, s) = (1040.0, 1570.0, 1.77);
        // At the 100 m/s Hugoniot state eta = u/Us.
        let eta = 100.0 / (c0 + s * 100.0);
        let rho = rho0 / (1.0 - eta);
        let e = volumetric_elastic_energy(&mat, 1.0, rho);
        // Trapezoid rule of (1/rho0) p(eta') over [0, eta].
        let n = 20000;
        let mut num = 0.0;
        for k in 0..n {
            let p = |x: f64| rho0 * c0 * c0 * x / (1.0 - s * x).powi(2);
            let (a, b) = (eta * k as f64 / n as f64, eta * (k + 1) as f64 / n as f64);
            num += 0.5 * (p(a) + p(b)) * (b - a) / rho0;
        }
        assert!((e / num - 1.0).abs() < 1e-6, "{e} vs {num}");
        assert_eq!(volumetric_elastic_energy(&mat, 1.0, rho0), 0.0);
        assert_eq!(volumetric_elastic_energy(&mat, 1.0, 0.9 * rho0), 0.0);
    }
}
