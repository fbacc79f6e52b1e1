//! Von Mises radial return (docs/theory.md section 6; seed 000 section 2.2).
//!
//! With J2 = S:S/2 and sigma_eq = sqrt(3 J2) = sqrt(3/2 S:S): if sigma_eq > Y then
//! S <- S Y / sigma_eq and the equivalent plastic strain grows by (sigma_eq - Y)/(3G).
//! Units: Pa for S, Y, G; the plastic strain is dimensionless.

use crate::particles::double_dot;

/// Returns `s` to the yield surface of radius `y` (Pa) and gives the equivalent plastic
/// strain increment (sigma_eq - Y)/(3G), zero when the trial state is elastic.
/// A non-positive `y` (e.g. at melt) zeroes `s`.
#[inline]
pub fn radial_return(s: &mut [f64; 6], y: f64, g: f64) -> f64 {
    let y = y.max(0.0);
    // The elastic test on sigma_eq^2 = 3/2 S:S, before the square root: an elastic
    // particle then does not wait for the root.
    let q = 1.5 * double_dot(s);
    if q <= y * y {
        return 0.0;
    }
    // sigma_eq, as `von_mises` gives it.
    let seq = q.sqrt();
    if seq <= y {
        return 0.0;
    }
    let f = y / seq;
    for v in s.iter_mut() {
        *v *= f;
    }
    if g > 0.0 {
        (seq - y) / (3.0 * g)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::super::{update, von_mises, StrengthState};
    use super::*;
    use crate::material::Strength;

    #[test]
    fn elastic_state_untouched() {
        let mut s = [1.0, -0.5, -0.5, 0.0, 0.0, 0.0];
        let s0 = s;
        assert_eq!(radial_return(&mut s, 10.0, 1.0), 0.0);
        assert_eq!(s, s0);
    }

    #[test]
    fn perfectly_plastic_uniaxial_strain() {
        let g = 4.0e10;
        let y = 1.0e9;
        let model = Strength::ElasticPerfectlyPlastic(
            super::super::elastic_perfectly_plastic::ElasticPerfectlyPlastic {
                shear_modulus: g,
                yield_stress: y,
            },
        );
        let edot = 1.0e5;
        let dt = 1.0e-9;
        let rho = 7800.0;
        let cv = 450.0;
        let mut grad_v = [[0.0; 3]; 3];
        grad_v[0][0] = -edot;
        let mut st = StrengthState {
            temperature: 300.0,
            ..Default::default()
        };
        // Yield at von Mises 2 G eps = Y.
        let eps_y = y / (2.0 * g);
        let steps = 1000;
        let mut eps_at_yield_state = None;
        for i in 0..steps {
            update(
                &model,
                &super::super::StrengthContext::at_rest(Some(cv), rho, &grad_v, dt),
                &mut st,
            );
            let eps = edot * dt * (i + 1) as f64;
            if eps > eps_y + 1e-12 {
                let seq = von_mises(&st.stress_dev);
                assert!((seq - y).abs() < 1e-6 * y, "seq {seq}");
                if eps_at_yield_state.is_none() {
                    eps_at_yield_state = Some((eps, st.plastic_strain));
                }
            } else {
                assert!(st.plastic_strain < 1e-15);
            }
        }
        let eps_end = edot * dt * steps as f64;
        let (eps1, ep1) = eps_at_yield_state.unwrap();
        // Equivalent plastic strain sqrt(2/3 e_p:e_p) per unit uniaxial strain: the whole
        // deviatoric increment diag(-2/3, 1/3, 1/3) deps is plastic, so deps_p/deps = 2/3.
        let ratio = (st.plastic_strain - ep1) / (eps_end - eps1);
        assert!((ratio - 2.0 / 3.0).abs() < 1e-6, "ratio {ratio}");
        assert!((st.plastic_strain - 2.0 / 3.0 * (eps_end - eps_y)).abs() < 1e-9);
        assert!((st.plastic_strain_rate - 2.0 / 3.0 * edot).abs() < 1e-6 * edot);
        // Plastic work heating: dT = Y eps_p / (rho c_v).
        let dt_expected = y * st.plastic_strain / (rho * cv);
        assert!((st.temperature - 300.0 - dt_expected).abs() < 1e-9 * dt_expected);
        // Uniaxial-strain deviator at yield: S_xx = -2Y/3, S_yy = S_zz = Y/3.
        let s = st.stress_dev;
        assert!((s[0] + 2.0 * y / 3.0).abs() < 1e-6 * y);
        assert!((s[1] - y / 3.0).abs() < 1e-6 * y);
        assert!((s[0] + s[1] + s[2]).abs() < 1e-6);
    }
}
