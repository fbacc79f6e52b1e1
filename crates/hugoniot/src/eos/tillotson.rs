//! Tillotson EOS (J. H. Tillotson, "Metallic equations of state for hypervelocity
//! impact", General Atomic report GA-3216, 1962; in the notation of H. J. Melosh, "Impact
//! Cratering: A Geologic Process", 1989, Appendix II, eq. AII.1-AII.5):
//!
//! ```text
//! eta = rho/rho0,  mu = eta - 1,  z = rho0/rho - 1,  omega = e/(e0 eta^2) + 1
//! compressed (mu >= 0, or mu < 0 with e <= e_iv):
//!     p_c = [a + b/omega] rho e + A mu + B mu^2
//! expanded (mu < 0 and e >= e_cv):
//!     p_e = a rho e + [b rho e/omega + A mu exp(-beta z)] exp(-alpha z^2)
//! intermediate (mu < 0 and e_iv < e < e_cv): the interpolation in energy
//!     p = [(e - e_iv) p_e + (e_cv - e) p_c]/(e_cv - e_iv)
//! ```
//!
//! `a`, `b`, `alpha`, `beta` are pure numbers; `A`, `B` in Pa; `e0`, `e_iv` (incipient
//! vaporisation), `e_cv` (complete vaporisation) in J/kg; rho, rho0 kg/m^3; e J/kg; p Pa
//! (compression positive). The scenario keys are Tillotson's symbols (case-sensitive:
//! `a` and `A` are different constants). The cold expanded states (mu < 0, e <= e_iv) use
//! the compressed form, as Melosh (1989) and Benz & Asphaug (1999) do: the solid in
//! tension.
//!
//! The sound speed is the isentropic derivative `c^2 = dp/drho|_s = dp/drho|_e +
//! (p/rho^2) dp/de|_rho` of each branch, analytically (see
//! [`pressure_and_sound_speed_sq`]), and in the intermediate region the derivative of the
//! interpolation (which includes `(p_e - p_c)/(e_cv - e_iv)` in `dp/de`). It can be
//! negative in tension (e.g. where `A + 2 B mu < 0`) and in the intermediate region; the
//! floor of `Eos::evaluate` then keeps `c >= 1e-3 sqrt(A/rho0)` (the reference sound
//! speed), which only guards the time step and the viscosity (the pressure is never
//! altered).

use super::{short_number, EosModel};
use crate::material::model::{ensure, required, Model, Param, ParamError};

/// `eos = { model = "tillotson", a, b, A, B, alpha, beta, e0, e_iv, e_cv }` (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tillotson {
    pub a: f64,
    pub b: f64,
    /// A, Pa.
    pub big_a: f64,
    /// B, Pa.
    pub big_b: f64,
    pub alpha: f64,
    pub beta: f64,
    /// e0, J/kg.
    pub e0: f64,
    /// Energy of incipient vaporisation, J/kg.
    pub e_iv: f64,
    /// Energy of complete vaporisation, J/kg.
    pub e_cv: f64,
}

impl Model for Tillotson {
    const NAME: &'static str = "tillotson";
    const PARAMS: &'static [Param] = &[
        required("a", "", "Tillotson a (the limit of the Gruneisen parameter at large expansion)"),
        required("b", "", "Tillotson b (a + b is the Gruneisen parameter at rho0, e = 0)"),
        required("A", "Pa", "Tillotson A (the bulk modulus at rho0)"),
        required("B", "Pa", "Tillotson B (the coefficient of mu^2)"),
        required("alpha", "", "Tillotson alpha (decay of the b term in expansion)"),
        required("beta", "", "Tillotson beta (decay of the A term in expansion)"),
        required("e0", "J/kg", "Tillotson e0 (the energy scale of the b term)"),
        required("e_iv", "J/kg", "energy of incipient vaporisation"),
        required("e_cv", "J/kg", "energy of complete vaporisation, > e_iv"),
    ];
    fn from_values(v: &[f64]) -> Self {
        Tillotson {
            a: v[0],
            b: v[1],
            big_a: v[2],
            big_b: v[3],
            alpha: v[4],
            beta: v[5],
            e0: v[6],
            e_iv: v[7],
            e_cv: v[8],
        }
    }
    fn values(&self) -> Vec<f64> {
        vec![
            self.a, self.b, self.big_a, self.big_b, self.alpha, self.beta, self.e0, self.e_iv,
            self.e_cv,
        ]
    }
    fn check(&self) -> Result<(), ParamError> {
        let nonneg = |key: &'static str, x: f64| {
            ensure(x >= 0.0, key, || format!("must be >= 0, got {x:?}"))
        };
        nonneg("a", self.a)?;
        nonneg("b", self.b)?;
        let big_a = self.big_a;
        ensure(big_a > 0.0, "A", || {
            format!("the bulk modulus A must be > 0 (Pa), got {big_a:?}")
        })?;
        nonneg("alpha", self.alpha)?;
        nonneg("beta", self.beta)?;
        let e0 = self.e0;
        ensure(e0 > 0.0, "e0", || format!("must be > 0 (J/kg), got {e0:?}"))?;
        let e_iv = self.e_iv;
        ensure(e_iv >= 0.0, "e_iv", || {
            format!("must be >= 0 (J/kg), got {e_iv:?}")
        })?;
        let e_cv = self.e_cv;
        ensure(e_cv > e_iv, "e_cv", || {
            format!("must exceed e_iv ({e_iv:?} J/kg), got {e_cv:?}")
        })
    }
}

/// The compressed form and its partial derivatives: `(p, dp/drho|_e, dp/de|_rho)`.
#[inline]
fn compressed(t: &Tillotson, rho0: f64, rho: f64, e: f64) -> (f64, f64, f64) {
    let eta = rho / rho0;
    let mu = eta - 1.0;
    let w = e / (t.e0 * eta * eta);
    let omega = w + 1.0;
    let g = t.a + t.b / omega;
    let p = g * rho * e + t.big_a * mu + t.big_b * mu * mu;
    // d omega/d rho = -2 w/rho, d omega/d e = w/e = 1/(e0 eta^2).
    let b_w = t.b * w / (omega * omega);
    let dp_drho = g * e + 2.0 * b_w * e + (t.big_a + 2.0 * t.big_b * mu) / rho0;
    let dp_de = rho * (g - b_w);
    (p, dp_drho, dp_de)
}

/// The expanded form and its partial derivatives: `(p, dp/drho|_e, dp/de|_rho)`.
#[inline]
fn expanded(t: &Tillotson, rho0: f64, rho: f64, e: f64) -> (f64, f64, f64) {
    let eta = rho / rho0;
    let mu = eta - 1.0;
    let z = rho0 / rho - 1.0;
    let w = e / (t.e0 * eta * eta);
    let omega = w + 1.0;
    let exp_beta = (-t.beta * z).exp();
    let exp_alpha = (-t.alpha * z * z).exp();
    let q = t.b * rho * e / omega + t.big_a * mu * exp_beta;
    let p = t.a * rho * e + q * exp_alpha;
    // dz/drho = -rho0/rho^2.
    let dz_drho = -rho0 / (rho * rho);
    let b_w = t.b * w / (omega * omega);
    let dq_drho = t.b * e / omega
        + 2.0 * b_w * e
        + t.big_a * exp_beta / rho0
        - t.big_a * mu * t.beta * exp_beta * dz_drho;
    let dexp_alpha_drho = -2.0 * t.alpha * z * dz_drho * exp_alpha;
    let dp_drho = t.a * e + dq_drho * exp_alpha + q * dexp_alpha_drho;
    let dq_de = t.b * rho / omega - t.b * rho * w / (omega * omega);
    let dp_de = t.a * rho + dq_de * exp_alpha;
    (p, dp_drho, dp_de)
}

/// Which form of the EOS holds at (rho, e) (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Branch {
    /// mu >= 0, or mu < 0 with e <= e_iv.
    Compressed,
    /// mu < 0, e_iv < e < e_cv.
    Intermediate,
    /// mu < 0, e >= e_cv.
    Expanded,
}

impl Tillotson {
    /// The branch at density `rho` and energy `e` (module doc).
    pub fn branch(&self, rho0: f64, rho: f64, e: f64) -> Branch {
        if rho >= rho0 || e <= self.e_iv {
            Branch::Compressed
        } else if e >= self.e_cv {
            Branch::Expanded
        } else {
            Branch::Intermediate
        }
    }
}

/// Pressure (Pa) and unfloored squared sound speed (m^2/s^2) of the Tillotson EOS
/// (module doc), with per branch
///
/// ```text
/// compressed:  dp/drho|_e = (a + b/omega) e + 2 b e w/omega^2 + (A + 2 B mu)/rho0
///              dp/de|_rho = rho (a + b/omega - b w/omega^2),       w = omega - 1
/// expanded:    with q = b rho e/omega + A mu exp(-beta z), E = exp(-alpha z^2):
///              dp/drho|_e = a e + E [b e/omega + 2 b e w/omega^2 + (A/rho0) exp(-beta z)
///                           + A mu beta exp(-beta z) rho0/rho^2] + q E 2 alpha z rho0/rho^2
///              dp/de|_rho = a rho + E b rho (1/omega - w/omega^2)
/// intermediate: the derivatives of the interpolation, with dp/de gaining
///              (p_e - p_c)/(e_cv - e_iv)
/// ```
///
/// and `c^2 = dp/drho|_e + (p/rho^2) dp/de|_rho`. Requires rho > 0.
#[inline]
pub fn pressure_and_sound_speed_sq(t: &Tillotson, rho0: f64, rho: f64, e: f64) -> (f64, f64) {
    let (p, dp_drho, dp_de) = match t.branch(rho0, rho, e) {
        Branch::Compressed => compressed(t, rho0, rho, e),
        Branch::Expanded => expanded(t, rho0, rho, e),
        Branch::Intermediate => {
            let (pc, dc_drho, dc_de) = compressed(t, rho0, rho, e);
            let (pe, de_drho, de_de) = expanded(t, rho0, rho, e);
            let span = t.e_cv - t.e_iv;
            let (fe, fc) = ((e - t.e_iv) / span, (t.e_cv - e) / span);
            (
                fe * pe + fc * pc,
                fe * de_drho + fc * dc_drho,
                fe * de_de + fc * dc_de + (pe - pc) / span,
            )
        }
    };
    (p, dp_drho + p / (rho * rho) * dp_de)
}

impl EosModel for Tillotson {
    #[inline]
    fn pressure_and_sound_speed_sq(&self, rho0: f64, rho: f64, e: f64) -> (f64, f64) {
        pressure_and_sound_speed_sq(self, rho0, rho, e)
    }
    /// `sqrt(A/rho0)`: at rho0 and e = 0, p = 0 and c^2 = A/rho0.
    fn reference_sound_speed(&self, rho0: f64) -> f64 {
        (self.big_a / rho0).max(0.0).sqrt()
    }
    fn describe(&self) -> String {
        format!(
            "a = {}, b = {}, A = {} Pa, B = {} Pa, alpha = {}, beta = {}, e0 = {} J/kg, \
             e_iv = {} J/kg, e_cv = {} J/kg",
            self.a,
            self.b,
            short_number(self.big_a),
            short_number(self.big_b),
            self.alpha,
            self.beta,
            short_number(self.e0),
            short_number(self.e_iv),
            short_number(self.e_cv)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RHO0: f64 = 2700.0;

    /// Aluminium, Tillotson (1962) as tabulated by Melosh (1989, Table AII.3), SI.
    fn aluminium() -> Tillotson {
        Tillotson {
            a: 0.5,
            b: 1.63,
            big_a: 75.2e9,
            big_b: 65.0e9,
            alpha: 5.0,
            beta: 5.0,
            e0: 5.0e6,
            e_iv: 3.0e6,
            e_cv: 13.9e6,
        }
    }

    /// Hand values on every branch. The expected numbers were computed once, independently
    /// of this code, by a sympy script (the formulas of Melosh 1989 eq. AII.1-AII.5 typed
    /// from the book, c^2 = dp/drho + p/rho^2 dp/de by sympy's exact differentiation,
    /// evaluated with 30 digits).
    #[test]
    fn hand_values_on_each_branch() {
        let t = aluminium();
        for (rho, e, branch, p_ref, c2_ref) in [
            (3000.0, 1.0e6, Branch::Compressed, 14_866_286_309.258_197, 43_955_383.842_074_67),
            (2500.0, 1.0e6, Branch::Compressed, -659_520_482.878_850_3, 26_192_381.644_830_43),
            (2000.0, 8.0e6, Branch::Intermediate, 4_230_172_253.385_514, 21_377_630.171_020_89),
            (2000.0, 20.0e6, Branch::Expanded, 22_426_480_435.821_19, 23_789_092.366_481_463),
            (2700.0, 0.0, Branch::Compressed, 0.0, 27_851_851.851_851_85),
        ] {
            assert_eq!(t.branch(RHO0, rho, e), branch, "{rho} {e}");
            let (p, c2) = pressure_and_sound_speed_sq(&t, RHO0, rho, e);
            assert!(
                (p - p_ref).abs() <= 1e-12 * p_ref.abs().max(1e9),
                "{rho} {e}: p {p} vs {p_ref}"
            );
            assert!(
                (c2 / c2_ref - 1.0).abs() < 1e-12,
                "{rho} {e}: c2 {c2} vs {c2_ref}"
            );
        }
        // The reference sound speed: sqrt(A/rho0) = 5277.5 m/s.
        assert!((t.reference_sound_speed(RHO0) - (75.2e9f64 / 2700.0).sqrt()).abs() < 1e-9);
    }

    /// The analytic c^2 against central differences on every branch, near its edges too.
    #[test]
    fn sound_speed_matches_finite_differences() {
        let t = aluminium();
        let p = |rho: f64, e: f64| pressure_and_sound_speed_sq(&t, RHO0, rho, e).0;
        for (rho, e) in [
            (3200.0, 2.0e6),
            (2800.0, 0.0),
            (2600.0, 2.0e6),
            (2200.0, 4.0e6),
            (1500.0, 10.0e6),
            (2400.0, 13.0e6),
            (1200.0, 30.0e6),
            (2650.0, 15.0e6),
        ] {
            let (p0, c2) = pressure_and_sound_speed_sq(&t, RHO0, rho, e);
            let (dr, de) = (rho * 1e-6, e.max(1e6) * 1e-6);
            let dp_drho = (p(rho + dr, e) - p(rho - dr, e)) / (2.0 * dr);
            let dp_de = (p(rho, e + de) - p(rho, e - de)) / (2.0 * de);
            let fd = dp_drho + p0 / (rho * rho) * dp_de;
            assert!(
                (c2 - fd).abs() < 1e-6 * fd.abs().max(1e6),
                "{rho} {e}: {c2} vs {fd}"
            );
        }
    }

    /// The interpolation joins the compressed form at e_iv and the expanded one at e_cv,
    /// and the compressed and expanded forms meet at rho0 (where z = mu = 0).
    #[test]
    fn branches_are_continuous() {
        let t = aluminium();
        let p = |rho: f64, e: f64| pressure_and_sound_speed_sq(&t, RHO0, rho, e).0;
        for rho in [1500.0, 2200.0, 2690.0] {
            let (pc, _, _) = compressed(&t, RHO0, rho, t.e_iv);
            assert!((p(rho, t.e_iv * (1.0 + 1e-12)) - pc).abs() < 1e-6 * pc.abs().max(1e6));
            let (pe, _, _) = expanded(&t, RHO0, rho, t.e_cv);
            assert!((p(rho, t.e_cv * (1.0 - 1e-12)) - pe).abs() < 1e-6 * pe.abs().max(1e6));
        }
        for e in [0.0, 5e6, 2e7] {
            let (pc, _, _) = compressed(&t, RHO0, RHO0, e);
            let (pe, _, _) = expanded(&t, RHO0, RHO0, e);
            assert!((pc - pe).abs() < 1e-9 * pc.abs().max(1.0), "{e}: {pc} {pe}");
        }
    }

    #[test]
    fn checks_name_the_key() {
        let mut t = aluminium();
        assert_eq!(t.check(), Ok(()));
        t.big_a = -1.0;
        assert_eq!(t.check().unwrap_err().key, "A");
        let mut t = aluminium();
        t.e_cv = t.e_iv;
        assert_eq!(t.check().unwrap_err().key, "e_cv");
        let t = Tillotson::from_values(&aluminium().values());
        assert_eq!(t, aluminium());
    }
}
