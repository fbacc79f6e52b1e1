//! The SPH sums (docs/theory.md section 2). Two gathers per rate evaluation:
//!
//! - pass 1 (`kinematics`): the Randles-Libersky correction matrix, the density rate (or
//!   summation density), the velocity gradient and the XSPH velocity;
//! - pass 2 (`momentum_energy`): acceleration and energy rate with artificial viscosity.
//!
//! Each pass is a gather: particle i reads its neighbours and writes only its own
//! entries, in parallel without atomics; the per-i sums run in the fixed neighbour-list
//! order, so any thread count gives the same bits.

pub mod artificial_stress;
pub mod kinematics;
#[cfg(target_arch = "x86_64")]
mod kinematics_avx512;
pub mod mixed;
pub mod momentum_energy;
#[cfg(target_arch = "x86_64")]
mod momentum_energy_avx512;
pub mod monaghan_viscosity;
pub(crate) mod pair;
#[doc(hidden)]
pub mod reference;

/// The instruction-set dispatch, now `crate::simd::isa`, under its old path (the EOS's
/// lanes, the bench and the tests name it here).
pub use crate::simd::isa;

use crate::kernel::Kernel;
use crate::math::{Matrix, Vector};
use crate::scenario::Viscosity;

/// Parameters of the SPH sums that do not change during a run.
#[derive(Debug, Clone, Copy)]
pub struct SphParams {
    pub kernel: Kernel,
    pub viscosity: Viscosity,
    pub xsph: f64,
    pub gradient_correction: bool,
    pub summation_density: bool,
    /// Some material carries deviatoric stress: pass 2 uses the full stress tensor.
    pub strength: bool,
    /// Monaghan/Gray artificial stress (epsilon, n), None when off.
    pub artificial_stress: Option<(f64, f64)>,
    /// h0 / spacing, to recover the particle spacing dp = h / h_factor.
    pub h_factor: f64,
    /// delta of the density diffusion (delta-SPH; 0 = off).
    pub density_diffusion: f64,
    /// The pair passes in single precision (`mixed`, `[sph] precision = "mixed"`).
    pub mixed: bool,
}

/// Rates and per-step scratch, one entry per owned particle.
#[derive(Debug, Clone, Default)]
pub struct Rates<const D: usize> {
    /// Half the Randles-Libersky correction, L_i / 2 (empty when off). L_i is symmetric
    /// (the inverse of a symmetric M_i), and kept as its upper triangle (`math::Sym`):
    /// pass 2 reads six values of each neighbour, not nine. Halved (exactly) because pass 2
    /// uses the mean (L_i + L_j)/2, which is then L_i/2 + L_j/2 bit for bit.
    pub half_correction: Vec<crate::math::Sym>,
    /// d rho / dt, kg/(m^3 s).
    pub drho: Vec<f64>,
    /// Summation density (only when `summation_density`), kg/m^3.
    pub rho_sum: Vec<f64>,
    /// Velocity gradient (grad v)^ab = d v^a / d x^b, 1/s.
    pub grad_v: Vec<Matrix<D>>,
    /// XSPH velocity correction, m/s (zero when off).
    pub xsph_dv: Vec<Vector<D>>,
    /// Acceleration, m/s^2.
    pub acc: Vec<Vector<D>>,
    /// d e / dt, W/kg.
    pub de: Vec<f64>,
    /// Largest |mu_ij| of the viscosity over i's neighbours, m/s (for the time step).
    pub max_mu: Vec<f64>,
    /// Artificial stress R_i (empty when off).
    pub art_stress: Vec<Matrix<D>>,
    /// Index of the first mirror-wall ghost (usize::MAX: none this evaluation).
    pub wall_ghost_start: usize,
    /// The part of `acc` that the mirror-wall ghosts exert (the wall's contact force per
    /// unit mass), m/s^2; filled when `wall_ghost_start` is set.
    pub acc_wall: Vec<Vector<D>>,
    /// The artificial-viscosity part of `acc_wall`, m/s^2 (the gauge reports how much of
    /// the contact pressure is numerical viscosity).
    pub acc_wall_av: Vec<Vector<D>>,
    /// Scratch of the pair loops on AVX2 CPUs: every particle's [h, c, rho, m] side by
    /// side, four values a particle (`pack_scalars`), so that four neighbours' are read as
    /// four vectors (`gather_avx2::scalars`) instead of sixteen loads. Each pass fills it
    /// from the particle arrays before it reads it: not part of the state, not in
    /// checkpoints. Between neighbour searches it holds the search's scratch memory
    /// (`Simulation::evaluate` lends it: `NeighborList::lend_scratch`).
    pub neighbour_scalars: Vec<f64>,
}

impl<const D: usize> Rates<D> {
    /// Write or read every field (checkpoints: the next step's first half-kick uses the
    /// rates of the last evaluation, at the predicted state, which cannot be recomputed
    /// from the final state).
    pub fn transfer(&mut self, c: &mut impl crate::checkpoint::Codec) {
        c.vec(&mut self.half_correction);
        c.vec(&mut self.drho);
        c.vec(&mut self.rho_sum);
        c.vec(&mut self.grad_v);
        c.vec(&mut self.xsph_dv);
        c.vec(&mut self.acc);
        c.vec(&mut self.de);
        c.vec(&mut self.max_mu);
        c.vec(&mut self.art_stress);
        c.usize(&mut self.wall_ghost_start);
        c.vec(&mut self.acc_wall);
        c.vec(&mut self.acc_wall_av);
    }

    /// Rates for n particles. The correction, summation-density and XSPH buffers are
    /// empty when `prm` turns their option off (80 B per particle in 3D).
    pub fn new(n: usize, prm: &SphParams) -> Self {
        let len = |on: bool| if on { n } else { 0 };
        Rates {
            half_correction: vec![
                crate::math::SYM_IDENTITY.map(|x| 0.5 * x);
                len(prm.gradient_correction)
            ],
            drho: vec![0.0; n],
            rho_sum: vec![0.0; len(prm.summation_density)],
            grad_v: vec![[[0.0; D]; D]; n],
            xsph_dv: vec![[0.0; D]; len(prm.xsph != 0.0)],
            acc: vec![[0.0; D]; n],
            de: vec![0.0; n],
            max_mu: vec![0.0; n],
            art_stress: Vec::new(),
            wall_ghost_start: usize::MAX,
            acc_wall: Vec::new(),
            acc_wall_av: Vec::new(),
            neighbour_scalars: Vec::new(),
        }
    }
}

/// `[h_j, c_j, rho_j, m_j]` for the first `len` particles into `out` (see
/// `Rates::neighbour_scalars`), returned as records, where a pass's lane loops read them:
/// on AVX2 and wider (`gather_avx2`) and where the pass runs in lanes (`lanes`: not its
/// AVX-512 register loop). Elsewhere no records (empty): the gathers then read the
/// particle arrays.
pub(crate) fn pack_scalars<'a, const D: usize>(
    p: &crate::particles::Particles<D>,
    len: usize,
    lanes: bool,
    out: &'a mut Vec<f64>,
) -> &'a [[f64; 4]] {
    let vector =
        crate::simd::isa::isa() != crate::simd::isa::Isa::Baseline && cfg!(target_arch = "x86_64");
    let arrays = [p.h.len(), p.sound_speed.len(), p.rho.len(), p.mass.len()];
    if !(lanes && vector) || arrays.iter().any(|&a| a < len) {
        return &[];
    }
    use rayon::prelude::*;
    out.resize(4 * len, 0.0);
    let rec: &mut [[f64; 4]] = bytemuck::cast_slice_mut(&mut out[..4 * len]);
    let (h, c, rho, m) = (
        &p.h[..len],
        &p.sound_speed[..len],
        &p.rho[..len],
        &p.mass[..len],
    );
    rec.par_iter_mut()
        .with_min_len(4096)
        .enumerate()
        .for_each(|(j, r)| *r = [h[j], c[j], rho[j], m[j]]);
    rec
}

/// Whether the pair loops written in AVX-512 intrinsics (`kinematics_avx512`,
/// `momentum_energy_avx512`: the cubic spline in 2D and 3D) serve a kernel in `dim`
/// dimensions: the instruction set in use is AVX-512 (x86-64 only).
pub(crate) fn cubic_avx512(k: &crate::kernel::Kernel, dim: usize) -> bool {
    cfg!(target_arch = "x86_64")
        && crate::simd::isa::isa() == crate::simd::isa::Isa::Avx512
        && k.kind == crate::scenario::KernelKind::CubicSpline
        && (dim == 2 || dim == 3)
}
