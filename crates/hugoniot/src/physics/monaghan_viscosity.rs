//! Monaghan artificial viscosity (Monaghan & Gingold 1983; seed 000 eq. 16-17;
//! docs/theory.md section 4).

/// Pi_ij = (-alpha cbar mu + beta mu^2) / rhobar when v_ij . x_ij < 0 (approaching), else 0,
/// with mu = hbar (v_ij . x_ij) / (|x_ij|^2 + eta^2 hbar^2). Units: m^2/s^2 / (kg/m^3),
/// i.e. the same as p/rho^2. Returns (Pi_ij, mu_ij); mu_ij <= 0 where Pi is active.
/// Symmetric in i, j: every argument is a pair mean or a pair product.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pi_ij(
    vx: f64,
    r2: f64,
    h_bar: f64,
    c_bar: f64,
    rho_bar: f64,
    alpha: f64,
    beta: f64,
    eta: f64,
) -> (f64, f64) {
    // Branch-free: whether a pair approaches is close to a coin toss in a pair loop, and a
    // mispredicted branch costs more than the division it would skip. mu = 0 (so Pi = 0)
    // for a receding pair.
    let mu = h_bar * vx.min(0.0) / (r2 + eta * eta * h_bar * h_bar);
    ((-alpha * c_bar * mu + beta * mu * mu) / rho_bar, mu)
}

/// `pi_ij` with the two reciprocals given: inv_den = 1/(r^2 + eta^2 hbar^2) and
/// inv_rho_bar = 1/rhobar (the pair loop gets them from one division with the others).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pi_ij_inv(
    vx: f64,
    h_bar: f64,
    inv_den: f64,
    c_bar: f64,
    inv_rho_bar: f64,
    alpha: f64,
    beta: f64,
) -> (f64, f64) {
    super::pair::monaghan(vx, h_bar, inv_den, c_bar, inv_rho_bar, alpha, beta)
}

/// One step of the Morris & Monaghan (1997) switch for particle i:
///
///   d alpha/dt = -(alpha - alpha_min) / tau + S (alpha_max - alpha),
///   tau = h / (decay c),  S = max(-div v, 0),
///
/// integrated backward-Euler over dt (stable for any dt, and alpha stays in
/// [alpha_min, alpha_max]). In steady, smooth compression such as the stagnation flow of a
/// jet on a wall, alpha settles at alpha_min + tau S (alpha_max - alpha): a few per cent of
/// alpha_max, where a constant alpha adds a bulk-viscous pressure ~ rho alpha c h |div v|.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn switch_alpha(
    alpha: f64,
    alpha_min: f64,
    alpha_max: f64,
    decay: f64,
    h: f64,
    c: f64,
    div_v: f64,
    dt: f64,
) -> f64 {
    let inv_tau = decay * c / h;
    let s = (-div_v).max(0.0);
    let a = (alpha + dt * (inv_tau * alpha_min + s * alpha_max)) / (1.0 + dt * (inv_tau + s));
    a.clamp(alpha_min, alpha_max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switch_decays_in_smooth_flow_and_rises_in_compression() {
        // No compression: alpha relaxes to alpha_min with time constant h / (decay c).
        let (h, c) = (1e-3, 1500.0);
        let tau = h / (0.2 * c);
        let mut a = 1.0;
        let dt = tau / 1000.0;
        for _ in 0..1000 {
            a = switch_alpha(a, 0.05, 1.0, 0.2, h, c, 0.0, dt);
        }
        let exact = 0.05 + 0.95 * (-1.0f64).exp();
        assert!((a - exact).abs() < 1e-3, "{a} against {exact}");
        // Steady compression: the fixed point alpha = (alpha_min/tau + S alpha_max)/(1/tau + S).
        let s = 4000.0;
        let mut a = 0.05;
        for _ in 0..100_000 {
            a = switch_alpha(a, 0.05, 1.0, 0.2, h, c, -s, dt);
        }
        let fixed = (0.05 / tau + s) / (1.0 / tau + s);
        assert!((a - fixed).abs() < 1e-9, "{a} against {fixed}");
        assert!(a < 0.07);
        // Expansion is not a source; a huge step lands on the fixed point, within bounds.
        assert_eq!(switch_alpha(0.05, 0.05, 1.0, 0.2, h, c, 1e6, 1.0), 0.05);
        let big = switch_alpha(0.05, 0.05, 1.0, 0.2, h, c, -1e9, 1.0);
        assert!(big > 0.99 && big <= 1.0);
    }

    #[test]
    fn viscosity_acts_only_on_approach_and_is_positive() {
        let (p, mu) = pi_ij(-1.0, 1e-4, 0.012, 5000.0, 2785.0, 1.0, 1.0, 0.1);
        assert!(p > 0.0 && mu < 0.0);
        let mu_hand = -0.012 / (1e-4 + 0.01 * 0.012 * 0.012);
        assert!((mu - mu_hand).abs() < 1e-15);
        assert!((p - (5000.0 * -mu_hand + mu_hand * mu_hand) / 2785.0).abs() < 1e-12);
        assert_eq!(
            pi_ij(1.0, 1e-4, 0.012, 5000.0, 2785.0, 1.0, 1.0, 0.1),
            (0.0, 0.0)
        );
    }
}
