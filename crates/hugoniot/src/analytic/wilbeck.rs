//! Wilbeck's bird-strike theory: a soft (fluid-like) projectile hitting a rigid wall
//! (docs/theory.md section 12; docs/validation.md V5; seed 003, Allaeys et al., sections 2 and 5.4,
//! after J. S. Wilbeck, "Impact behavior of low strength projectiles", AFML-TR-77-134, 1978).
//! SI units, compression positive, the wall at x = 0 and the projectile moving towards it at
//! the normal speed `v >= 0`.
//!
//! The projectile is a gamma0 = 0 Mie-Gruneisen material with a linear Us-up Hugoniot
//! (rho0, c0, s), i.e. seed 003 eq. 7 (docs/theory.md section 5 with gamma0 = 0):
//!
//! ```text
//! p(eta) = rho0 c0^2 eta/(1 - s eta)^2,   eta = 1 - rho0/rho      (pressure depends on rho only)
//! ```
//!
//! **Shock regime** (seed 003 eq. 1-3). The front stops instantly against the wall; the shock
//! runs back into the projectile with the particle-velocity jump `up = v`:
//!
//! ```text
//! Us    = c0 + s v                     shock speed relative to the unshocked projectile
//! p_H   = rho0 Us v                    Hugoniot (shock) pressure
//! rho_H = rho0 Us/(Us - v),  eta_H = v/Us                  (and p(eta_H) = p_H exactly)
//! w     = Us - v                       shock-front speed in the wall frame = relative to the
//!                                      shocked material, which is at rest against the wall
//! v_r   = sqrt(dp/drho) at p_H = c0 sqrt((1 + s eta_H)(1 - eta_H)^2/(1 - s eta_H)^3)
//! t_D   = a/v_r                        shock duration: the release from the edge of a flat
//!                                      face of radius (half-width) a reaches the axis
//! ```
//!
//! `v_r` is the sound speed of the shocked material (at rest, so also in the wall frame),
//! from `dp/deta = rho0 c0^2 (1 + s eta)/(1 - s eta)^3` and `deta/drho = (1 - eta)^2/rho0`;
//! it equals the EOS's own sound speed there ([`crate::eos::mie_gruneisen`] with gamma0 = 0)
//! and shared/tools/reference.py's central difference. `v_r > w` always (for s > 0):
//! `v_r^2/w^2 = (1 + s eta_H)/(1 - s eta_H)`.
//!
//! **Oblique impact.** Wilbeck's critical angle between the flat face and the wall, below
//! which the shock is the same as at normal incidence (and above which none forms), is
//! `phi_crit = asin(v/Us)`: 3.28 deg for gelatine at 100 m/s. Seed 003 (section 5.2) finds no
//! such sharp limit: the contact pressure rises to about 190% of p_H at 3-4 deg.
//!
//! **Steady regime** (seed 003 eq. 4-6; Bernoulli, incompressible). Stagnation pressure
//! `p_s = rho0 v^2/2`, measured as the mean over `[T/3, 2T/3]` with `T = L/v` the impact
//! duration of a projectile of length L (seed 003 section 5.5). Radial distributions:
//!
//! ```text
//! p(r) = p_s exp(-zeta1 (r/a)^2),                          zeta1 = 0.5     (eq. 5)
//! p(r) = p_s (1 - 3 (r/(zeta2 a))^2 + (r/(zeta2 a))^3),    zeta2 = 2.58    (eq. 6)
//! ```
//!
//! The cubic of eq. 6, as printed in seed 003 and docs/theory.md, falls to zero at
//! `r/(zeta2 a) = 1 - 2 sin(10 deg) = 0.6527` (r = 1.684 a), is negative from there to
//! `r/(zeta2 a) = 1 + 2 cos(20 deg) = 2.879` and positive again beyond; we clamp it at 0 from its
//! first zero on ([`radial_steady_pressure_cubic`]). The Gaussian carries exactly the
//! projectile's momentum flux, `int p 2 pi r dr = rho0 v^2 pi a^2` (that fixes zeta1 = 0.5);
//! the clamped cubic carries only 66.95% of it. The smoothstep form
//! `1 - 3 x^2 + 2 x^3` (zero with zero slope at x = 1) would carry exactly 100% with
//! `zeta2 = sqrt(20/3) = 2.582`, which is presumably where the seed's "2.58 from the momentum
//! equilibrium" comes from; see [`radial_steady_pressure_smoothstep`].
//!
//! **Elastic (shock) energy of a flat cylinder** (seed 003 section 5.4, eq. 8-12). The
//! compression work stored in the shocked region, `E = -int p dV`, with `dV = -V0 deta` along
//! the gamma0 = 0 EOS from eta = 0 to eta_H, per unit *unshocked* volume V0 (eq. 8):
//!
//! ```text
//! E/V0 = rho0 c0^2/s^2 [1/(1 - s eta_H) + ln(1 - s eta_H) - 1]      (< p_H eta_H/2 = rho0 v^2/2)
//! ```
//!
//! The shocked volume V (eq. 9-12) is the solid of revolution of the region between the
//! projectile's axis, the shock front `x_s = w t` and the release wave, a circle of radius
//! `r_r = v_r t` about the face's edge (x = 0, radial distance a):
//!
//! ```text
//! V(t) = pi int_{x0}^{x_s} (a - sqrt(r_r^2 - x^2))^2 dx
//!      = pi [a^2 x - a (x sqrt(r_r^2 - x^2) + r_r^2 asin(x/r_r)) + r_r^2 x - x^3/3]_{x0}^{x_s}
//! x0   = 0 for t <= a/v_r,  sqrt(r_r^2 - a^2) after (the release has vented the wall)
//! ```
//!
//! valid while `x0 < x_s`, i.e. until `t_close = a/sqrt(v_r^2 - w^2)` (eq. 12:
//! `x_s <= a/sqrt(v_r^2/w^2 - 1)`), when the release reaches the shock front on the axis;
//! V = 0 after. The energy is `E(t) = (E/V0) V0` with `V0 = V/(1 - eta_H)` (seed: "this last
//! substitution introduces the compressed volume"). The seed marks `t_D = a/v_r`, the end of
//! the shock pressure on the wall, on its curve (Fig. 15); for t > t_D the shocked region is a
//! lens that has left the wall (eq. 11's second branch), kept here as the seed does.
//!
//! *Which shock speed.* Seed 003 eq. 9 writes `x_s = v_s t` with v_s named as in eq. 1 (the
//! speed relative to the unshocked material, Us). We use `w = Us - v`, the speed of the front
//! relative to the shocked material (the same frame as the release wave, which runs through
//! the shocked material at v_r), because (1) V is the compressed volume (V0 = V/(1 - eta_H)):
//! in 1D, `V0 = pi a^2 w t/(1 - eta_H) = pi a^2 Us t` is exactly the unshocked volume swept, while
//! `x_s = Us t` would count it `Us/w` times (6% more at 100 m/s); and (2) the seed's second
//! analytic curve, with a release speed "175 m/s slower" (1648 m/s), only exists for a front
//! slower than 1648 m/s: with Us = 1747 m/s the release never overtakes the shock
//! (`x_s > r_r`), with w = 1647 m/s it does. [`shocked_volume_flat_cylinder`] takes the front
//! speed as an argument for either reading. For the seed's Fig. 15 case (a = 6 mm, 100 m/s,
//! gelatine) the peak is 0.561 J at 1.33 us with w (0.618 J at 1.39 us with Us).

use super::hugoniot::LinearHugoniot;
use std::f64::consts::PI;
use std::fmt::Write;

/// Seed 003 eq. 5: the Gaussian radial decay constant zeta1.
pub const ZETA1: f64 = 0.5;
/// Seed 003 eq. 6: the radial scale zeta2 of the cubic distribution.
pub const ZETA2: f64 = 2.58;
/// First zero of `1 - 3 x^2 + x^3`: `x = 1 - 2 sin(10 deg)`.
const CUBIC_FIRST_ZERO: f64 = 0.652_703_644_666_139_3;

/// The gamma0 = 0 Mie-Gruneisen pressure `p(eta) = rho0 c0^2 eta/(1 - s eta)^2`, Pa
/// (seed 003 eq. 7), for `0 <= eta < 1/s`.
pub fn pressure_gamma0_zero(h: &LinearHugoniot, eta: f64) -> f64 {
    let d = 1.0 - h.s * eta;
    h.rho0 * h.c0 * h.c0 * eta / (d * d)
}

/// The sound speed `sqrt(dp/drho)` of the gamma0 = 0 EOS at volumetric strain eta, m/s:
/// `c0 sqrt((1 + s eta)(1 - eta)^2/(1 - s eta)^3)` (module doc). At the Hugoniot state
/// `eta = v/Us` this is the release wave speed v_r (seed 003 eq. 3).
pub fn release_speed(h: &LinearHugoniot, eta: f64) -> f64 {
    let d = 1.0 - h.s * eta;
    h.c0 * ((1.0 + h.s * eta) * (1.0 - eta) * (1.0 - eta) / (d * d * d)).sqrt()
}

/// The compression energy `-int p dV` of the gamma0 = 0 EOS from eta = 0 to eta, per unit
/// unshocked volume, J/m^3 (seed 003 eq. 8 divided by V0):
/// `rho0 c0^2/s^2 [x/(1 - x) + ln(1 - x)]`, `x = s eta`.
pub fn compression_energy_density(h: &LinearHugoniot, eta: f64) -> f64 {
    let x = h.s * eta;
    h.rho0 * h.c0 * h.c0 / (h.s * h.s) * (x / (1.0 - x) + (-x).ln_1p())
}

/// Seed 003 eq. 5: `p_s exp(-0.5 (r/a)^2)`, Pa, at radial distance r from the axis of a
/// projectile of radius a (same length unit).
pub fn radial_steady_pressure_gaussian(steady_pressure: f64, r: f64, a: f64) -> f64 {
    let q = r / a;
    steady_pressure * (-ZETA1 * q * q).exp()
}

/// Seed 003 eq. 6 as printed (and docs/theory.md section 12): `p_s (1 - 3 x^2 + x^3)`,
/// `x = r/(2.58 a)`, Pa, clamped at 0 from its first zero on, `x >= 1 - 2 sin(10 deg) = 0.6527`
/// (r >= 1.684 a), where the cubic itself would go negative and later rise again. See the
/// module doc for its momentum balance (66.95% of `rho0 v^2 pi a^2`).
pub fn radial_steady_pressure_cubic(steady_pressure: f64, r: f64, a: f64) -> f64 {
    let x = (r / (ZETA2 * a)).abs();
    if x >= CUBIC_FIRST_ZERO {
        0.0
    } else {
        steady_pressure * (1.0 - 3.0 * x * x + x * x * x)
    }
}

/// The momentum-consistent cubic `p_s (1 - 3 x^2 + 2 x^3)`, `x = r/(zeta a)`, 0 for x >= 1,
/// with `zeta = sqrt(20/3) = 2.582` so that `int p 2 pi r dr = 2 p_s pi a^2 = rho0 v^2 pi a^2`
/// (the projectile's momentum flux). Not in the seed; see the module doc.
pub fn radial_steady_pressure_smoothstep(steady_pressure: f64, r: f64, a: f64) -> f64 {
    let x = (r / ((20.0f64 / 3.0).sqrt() * a)).abs();
    if x >= 1.0 {
        0.0
    } else {
        steady_pressure * (1.0 - 3.0 * x * x + 2.0 * x * x * x)
    }
}

/// `F(x) = a^2 x - a (x q + r_r^2 asin(x/r_r)) + r_r^2 x - x^3/3`, `q = sqrt(r_r^2 - x^2)`:
/// the antiderivative of `(a - q)^2` (seed 003 eq. 10), for `0 <= x <= r_r`.
fn volume_antiderivative(a: f64, rr: f64, x: f64) -> f64 {
    let q = (rr * rr - x * x).max(0.0).sqrt();
    let asin = (x / rr).clamp(-1.0, 1.0).asin();
    a * a * x - a * (x * q + rr * rr * asin) + rr * rr * x - x * x * x / 3.0
}

/// The compressed (shocked) volume of a flat-faced cylinder of radius `a` (m) at time `t` (s)
/// after impact, m^3 (seed 003 eq. 9-12, module doc): shock front at `front_speed * t` from
/// the wall, release circle of radius `release_speed * t` about the face's edge. 0 for
/// `t <= 0` and once the release has reached the front on the axis,
/// `t >= a/sqrt(release_speed^2 - front_speed^2)`.
///
/// # Panics
/// Unless `0 < front_speed < release_speed` (otherwise the release never overtakes the front
/// and eq. 10 does not apply).
pub fn shocked_volume_flat_cylinder(a: f64, front_speed: f64, release_speed: f64, t: f64) -> f64 {
    assert!(
        front_speed > 0.0 && front_speed < release_speed,
        "the shocked-volume model needs 0 < front speed ({front_speed}) < release speed \
         ({release_speed})"
    );
    if t <= 0.0 {
        return 0.0;
    }
    let rr = release_speed * t;
    let xs = front_speed * t;
    let x0 = if rr <= a {
        0.0
    } else {
        (rr * rr - a * a).sqrt()
    };
    if x0 >= xs {
        return 0.0;
    }
    let v = PI * (volume_antiderivative(a, rr, xs) - volume_antiderivative(a, rr, x0));
    v.max(0.0)
}

/// Bird strike of a projectile on a rigid wall at normal speed v (module doc): the shock and
/// steady-state references of Wilbeck's theory. SI units; angles in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WilbeckImpact {
    /// The projectile's Hugoniot (rho0, c0, s); the EOS is taken with gamma0 = 0.
    pub hugoniot: LinearHugoniot,
    /// Normal impact speed v, m/s (also the particle-velocity jump).
    pub velocity: f64,
    /// Shock speed relative to the unshocked projectile, `Us = c0 + s v`, m/s.
    pub shock_speed: f64,
    /// Shock-front speed in the wall frame (relative to the shocked material), `Us - v`, m/s.
    pub shock_front_speed: f64,
    /// Hugoniot pressure `p_H = rho0 Us v`, Pa.
    pub pressure: f64,
    /// Shocked density `rho0 Us/(Us - v)`, kg/m^3.
    pub density: f64,
    /// Shocked volumetric strain `eta_H = 1 - rho0/rho_H = v/Us`.
    pub eta: f64,
    /// Release wave speed `sqrt(dp/drho)` at p_H, m/s.
    pub release_speed: f64,
    /// Steady (stagnation) pressure `rho0 v^2/2`, Pa.
    pub steady_pressure: f64,
    /// Wilbeck's critical tilt angle `asin(v/Us)`, rad.
    pub critical_tilt: f64,
}

impl WilbeckImpact {
    /// The impact of a projectile with Hugoniot `h` at normal speed `v` (m/s, >= 0).
    pub fn new(h: &LinearHugoniot, v: f64) -> Self {
        let shock_speed = h.shock_speed(v);
        let eta = v / shock_speed;
        Self {
            hugoniot: *h,
            velocity: v,
            shock_speed,
            shock_front_speed: shock_speed - v,
            pressure: h.pressure(v),
            density: h.density(v),
            eta,
            release_speed: release_speed(h, eta),
            steady_pressure: 0.5 * h.rho0 * v * v,
            critical_tilt: (v / shock_speed).asin(),
        }
    }

    /// Wilbeck's critical tilt angle in degrees.
    pub fn critical_tilt_degrees(&self) -> f64 {
        self.critical_tilt.to_degrees()
    }

    /// Shock duration `a/v_r`, s, for a flat face of radius (or half-width) `a`, m.
    pub fn shock_duration(&self, a: f64) -> f64 {
        a / self.release_speed
    }

    /// Impact duration `T = L/v`, s, of a projectile of length `L`, m.
    pub fn impact_duration(&self, length: f64) -> f64 {
        length / self.velocity
    }

    /// The window `[T/3, 2T/3]` (s) over which the steady pressure is averaged.
    pub fn steady_window(&self, length: f64) -> (f64, f64) {
        let t = self.impact_duration(length);
        (t / 3.0, 2.0 * t / 3.0)
    }

    /// Seed 003 eq. 5 at radial distance r for radius a (see [`radial_steady_pressure_gaussian`]).
    pub fn radial_steady_pressure_gaussian(&self, r: f64, a: f64) -> f64 {
        radial_steady_pressure_gaussian(self.steady_pressure, r, a)
    }

    /// Seed 003 eq. 6, clamped at 0 (see [`radial_steady_pressure_cubic`]).
    pub fn radial_steady_pressure_cubic(&self, r: f64, a: f64) -> f64 {
        radial_steady_pressure_cubic(self.steady_pressure, r, a)
    }

    /// Elastic energy per unit unshocked volume of the shocked state, J/m^3 (seed 003 eq. 8).
    pub fn elastic_energy_density(&self) -> f64 {
        compression_energy_density(&self.hugoniot, self.eta)
    }

    /// Kinetic energy `rho0 pi a^2 L v^2/2` of a flat cylinder of radius a and length L, J.
    pub fn kinetic_energy_flat_cylinder(&self, a: f64, length: f64) -> f64 {
        0.5 * self.hugoniot.rho0 * PI * a * a * length * self.velocity * self.velocity
    }

    /// When the release reaches the shock front on the axis and the elastic energy of a flat
    /// cylinder of radius a is gone: `a/sqrt(v_r^2 - (Us - v)^2)`, s (seed 003 eq. 12).
    pub fn shocked_region_closes(&self, a: f64) -> f64 {
        let (vr, w) = (self.release_speed, self.shock_front_speed);
        a / ((vr - w) * (vr + w)).sqrt()
    }

    /// Elastic (shock) energy of a flat cylinder of radius `a` (m) at time `t` (s) after
    /// impact, J (seed 003 eq. 8-12, shock front at `(Us - v) t`; module doc). 0 for v = 0.
    pub fn elastic_energy_flat_cylinder(&self, a: f64, t: f64) -> f64 {
        if self.velocity <= 0.0 {
            return 0.0;
        }
        let v = shocked_volume_flat_cylinder(a, self.shock_front_speed, self.release_speed, t);
        self.elastic_energy_density() * v / (1.0 - self.eta)
    }

    /// The largest elastic energy of a flat cylinder of radius `a`: `(t_peak in s, E in J)`,
    /// from a scan of `[0, t_close]` refined by golden-section search (E(t) rises from 0,
    /// peaks once and falls back to 0 at t_close).
    pub fn elastic_energy_peak(&self, a: f64) -> (f64, f64) {
        if self.velocity <= 0.0 {
            return (0.0, 0.0);
        }
        let end = self.shocked_region_closes(a);
        let e = |t: f64| self.elastic_energy_flat_cylinder(a, t);
        const N: usize = 2000;
        let dt = end / N as f64;
        let best = (1..N)
            .max_by(|&i, &j| e(i as f64 * dt).total_cmp(&e(j as f64 * dt)))
            .unwrap_or(1);
        let (mut lo, mut hi) = ((best - 1) as f64 * dt, (best + 1) as f64 * dt);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..100 {
            let (t1, t2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if e(t1) < e(t2) {
                lo = t1;
            } else {
                hi = t2;
            }
        }
        let t = 0.5 * (lo + hi);
        (t, e(t))
    }
}

/// Elastic (shock) energy, J, of a flat cylinder of radius `a` (m) of the material `h`
/// hitting a rigid wall at normal speed `v` (m/s), at time `t` (s) after impact
/// (seed 003 eq. 8-12; [`WilbeckImpact::elastic_energy_flat_cylinder`]).
pub fn elastic_energy_flat_cylinder(h: &LinearHugoniot, v: f64, a: f64, t: f64) -> f64 {
    WilbeckImpact::new(h, v).elastic_energy_flat_cylinder(a, t)
}

/// The peak of [`elastic_energy_flat_cylinder`]: `(t_peak in s, E in J)`.
pub fn elastic_energy_peak_flat_cylinder(h: &LinearHugoniot, v: f64, a: f64) -> (f64, f64) {
    WilbeckImpact::new(h, v).elastic_energy_peak(a)
}

/// What `hugoniot shock --rigid-wall --flyer NAME --velocity V [--radius A] [--length L]`
/// prints: the Wilbeck references as an aligned table in engineering units (MPa, m/s, us,
/// deg, J), then, with a radius, the radial steady-pressure table at r/a = 0, 0.25, ..., 2.5.
pub fn format_wilbeck_report(
    name: &str,
    w: &WilbeckImpact,
    radius: Option<f64>,
    length: Option<f64>,
) -> String {
    let mut rows: Vec<(&str, String, &str)> = vec![
        (
            "impact velocity (normal)",
            format!("{:.2}", w.velocity),
            "m/s",
        ),
        (
            "Hugoniot pressure p_H",
            format!("{:.2}", w.pressure / 1e6),
            "MPa",
        ),
        (
            "shock speed Us (rel. unshocked)",
            format!("{:.2}", w.shock_speed),
            "m/s",
        ),
        (
            "shock front speed Us - v (wall)",
            format!("{:.2}", w.shock_front_speed),
            "m/s",
        ),
        ("shocked density", format!("{:.3}", w.density), "kg/m^3"),
        (
            "release wave speed v_r",
            format!("{:.2}", w.release_speed),
            "m/s",
        ),
        (
            "critical tilt angle asin(v/Us)",
            format!("{:.2}", w.critical_tilt_degrees()),
            "deg",
        ),
        (
            "steady pressure rho0 v^2/2",
            format!("{:.3}", w.steady_pressure / 1e6),
            "MPa",
        ),
    ];
    if let Some(a) = radius {
        rows.push((
            "shock duration a/v_r",
            format!("{:.3}", w.shock_duration(a) * 1e6),
            "us",
        ));
    }
    if let Some(l) = length {
        let (t1, t2) = w.steady_window(l);
        rows.push((
            "impact duration T = L/v",
            format!("{:.3}", w.impact_duration(l) * 1e6),
            "us",
        ));
        rows.push(("steady window from T/3", format!("{:.3}", t1 * 1e6), "us"));
        rows.push(("steady window to 2T/3", format!("{:.3}", t2 * 1e6), "us"));
    }
    if let Some(a) = radius {
        let (tp, ep) = w.elastic_energy_peak(a);
        rows.push(("elastic energy peak (flat cyl.)", format!("{:.4}", ep), "J"));
        rows.push(("elastic energy peak at", format!("{:.3}", tp * 1e6), "us"));
        rows.push((
            "elastic energy at a/v_r",
            format!(
                "{:.4}",
                w.elastic_energy_flat_cylinder(a, w.shock_duration(a))
            ),
            "J",
        ));
        if let Some(l) = length {
            let ke = w.kinetic_energy_flat_cylinder(a, l);
            rows.push(("kinetic energy (flat cyl.)", format!("{:.4}", ke), "J"));
            rows.push((
                "elastic energy peak / KE",
                format!("{:.2}", 100.0 * ep / ke),
                "%",
            ));
        }
    }
    let mut out = format!(
        "Bird strike (Wilbeck, seed 003): {name} at {:.2} m/s on a rigid wall\n\
         (linear Us-up Hugoniot, gamma0 = 0 EOS p = rho0 c0^2 eta/(1 - s eta)^2)\n\n",
        w.velocity
    );
    let label_w = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    let value_w = rows.iter().map(|r| r.1.len()).max().unwrap_or(0);
    for (label, value, unit) in &rows {
        let _ = writeln!(out, "  {label:<label_w$}  {value:>value_w$} {unit}");
    }
    if let Some(a) = radius {
        let _ = writeln!(
            out,
            "\nElastic energy: flat cylinder of radius a, seed 003 eq. 8-12, shock front at \
             (Us - v) t, release at v_r t.\n\
             \nSteady radial pressure, a = {:.3} mm (seed 003 eq. 5 and eq. 6, the cubic \
             clamped at 0 beyond r = 1.684 a):\n",
            a * 1e3
        );
        let _ = writeln!(
            out,
            "  {:>5}  {:>8}  {:>22}  {:>30}",
            "r/a", "r [mm]", "exp(-0.5 (r/a)^2) [MPa]", "1-3(r/2.58a)^2+(r/2.58a)^3 [MPa]"
        );
        for i in 0..=10 {
            let q = 0.25 * i as f64;
            let r = q * a;
            let _ = writeln!(
                out,
                "  {q:>5.2}  {:>8.3}  {:>22.4}  {:>30.4}",
                r * 1e3,
                w.radial_steady_pressure_gaussian(r, a) / 1e6,
                w.radial_steady_pressure_cubic(r, a) / 1e6
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gelatine() -> LinearHugoniot {
        LinearHugoniot::new(1040.0, 1570.0, 1.77)
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    /// docs/validation.md V5: p_H at 75, 100, 150, 200, 250 m/s, to the digits given.
    #[test]
    fn v5_hugoniot_pressures() {
        for (v, p_mpa) in [
            (75.0, 132.81),
            (100.0, 181.69),
            (150.0, 286.34),
            (200.0, 400.19),
            (250.0, 523.25),
        ] {
            let w = WilbeckImpact::new(&gelatine(), v);
            assert_eq!(format!("{:.2}", w.pressure / 1e6), format!("{p_mpa:.2}"));
            // The gamma0 = 0 EOS at the shocked density gives p_H back (seed 003 eq. 7).
            assert!(rel(pressure_gamma0_zero(&gelatine(), w.eta), w.pressure) < 1e-13);
            assert!(rel(1.0 - 1040.0 / w.density, w.eta) < 1e-13);
        }
    }

    /// docs/validation.md V5 at 100 m/s: release speed 1823.3 m/s, shock duration 3.29 us for
    /// a = 6 mm, steady pressure 5.2 MPa, critical angle 3.28 deg.
    #[test]
    fn v5_release_duration_steady_and_tilt() {
        let w = WilbeckImpact::new(&gelatine(), 100.0);
        assert_eq!(w.shock_speed, 1747.0);
        assert_eq!(w.shock_front_speed, 1647.0);
        assert_eq!(format!("{:.1}", w.release_speed), "1823.3");
        assert_eq!(format!("{:.2}", w.shock_duration(6e-3) * 1e6), "3.29");
        assert_eq!(format!("{:.1}", w.steady_pressure / 1e6), "5.2");
        assert!((w.steady_pressure - 5.2e6).abs() < 1e-6);
        assert_eq!(format!("{:.2}", w.critical_tilt_degrees()), "3.28");
        // The half-diagonal of the 12 x 12 mm prism, 8.49 mm: 4.65 us (seed 003 and
        // docs/validation.md say 4.26 us, which 8.49 mm / 1823.3 m/s does not give).
        let diag = 6e-3 * 2f64.sqrt();
        assert_eq!(format!("{:.2}", w.shock_duration(diag) * 1e6), "4.65");
        // Steady window of a 100 mm projectile at 100 m/s: T = 1 ms, [0.333, 0.667] ms.
        let (t1, t2) = w.steady_window(0.1);
        assert!((t1 - 1e-3 / 3.0).abs() < 1e-15 && (t2 - 2e-3 / 3.0).abs() < 1e-15);
    }

    /// The closed-form release speed is the EOS's own sound speed at the shocked state
    /// (gamma0 = 0, so dp/drho|_e is all of it) and the central difference of dp/drho.
    #[test]
    fn release_speed_is_the_eos_sound_speed() {
        let h = gelatine();
        for v in [10.0, 100.0, 250.0, 1000.0] {
            let w = WilbeckImpact::new(&h, v);
            let (p, c2) = crate::eos::mie_gruneisen::pressure_and_sound_speed_sq(
                h.c0,
                h.s,
                0.0,
                0.0,
                h.rho0,
                w.density,
                h.energy(v),
            );
            assert!(rel(p, w.pressure) < 1e-12, "{v}");
            assert!(rel(c2.sqrt(), w.release_speed) < 1e-12, "{v}");
            let p_of_rho = |rho: f64| pressure_gamma0_zero(&h, 1.0 - h.rho0 / rho);
            let d = 1e-5 * w.density;
            let fd = ((p_of_rho(w.density + d) - p_of_rho(w.density - d)) / (2.0 * d)).sqrt();
            assert!(rel(fd, w.release_speed) < 1e-8, "{v}");
            // Faster than the shock front, so the release always catches it.
            assert!(w.release_speed > w.shock_front_speed);
        }
        assert_eq!(release_speed(&h, 0.0), h.c0);
    }

    #[test]
    fn radial_curves() {
        let p = 5.2e6;
        let a = 6e-3;
        assert_eq!(radial_steady_pressure_gaussian(p, 0.0, a), p);
        assert_eq!(radial_steady_pressure_cubic(p, 0.0, a), p);
        assert!(
            rel(
                radial_steady_pressure_gaussian(p, a, a),
                p * (-0.5f64).exp()
            ) < 1e-15
        );
        // The cubic's first zero, r = 2.58 (1 - 2 sin 10 deg) a = 1.684 a, and 0 beyond
        // (the raw cubic is negative up to 2.879 x 2.58 a and positive after).
        let x0 = 1.0 - 2.0 * 10f64.to_radians().sin();
        assert!((CUBIC_FIRST_ZERO - x0).abs() < 1e-15);
        assert!((1.0 - 3.0 * x0 * x0 + x0 * x0 * x0).abs() < 1e-15);
        let r0 = ZETA2 * x0 * a;
        assert!((r0 / a - 1.684).abs() < 5e-4);
        assert!(radial_steady_pressure_cubic(p, 0.999 * r0, a) > 0.0);
        for q in [1.7, 2.0, 2.5, 5.0, 8.0, 100.0] {
            assert_eq!(radial_steady_pressure_cubic(p, q * a, a), 0.0, "{q}");
        }
        // Both decrease monotonically.
        let mut prev = (f64::INFINITY, f64::INFINITY);
        for i in 0..=100 {
            let r = 0.025 * i as f64 * a;
            let now = (
                radial_steady_pressure_gaussian(p, r, a),
                radial_steady_pressure_cubic(p, r, a),
            );
            assert!(now.0 < prev.0 && now.1 <= prev.1, "{i}");
            prev = now;
        }
    }

    /// Momentum balance `int p 2 pi r dr = rho0 v^2 pi a^2 = 2 p_s pi a^2` (module doc):
    /// exact for the Gaussian and the smoothstep, 66.95% for the clamped cubic of eq. 6.
    #[test]
    fn radial_curves_momentum_balance() {
        let (p, a) = (1.0, 1.0);
        let force = |f: &dyn Fn(f64) -> f64| {
            let n = 200_000;
            let dr = 20.0 / n as f64;
            (0..n)
                .map(|i| {
                    let r = (i as f64 + 0.5) * dr;
                    f(r) * 2.0 * PI * r * dr
                })
                .sum::<f64>()
                / (2.0 * PI)
        };
        let g = force(&|r| radial_steady_pressure_gaussian(p, r, a));
        let c = force(&|r| radial_steady_pressure_cubic(p, r, a));
        let s = force(&|r| radial_steady_pressure_smoothstep(p, r, a));
        assert!((g - 1.0).abs() < 1e-6, "{g}");
        assert!((s - 1.0).abs() < 1e-6, "{s}");
        assert!((c - 0.6695).abs() < 5e-4, "{c}");
    }

    #[test]
    fn energy_density_is_the_integral_of_p_deta() {
        let h = gelatine();
        let w = WilbeckImpact::new(&h, 100.0);
        let n = 100_000;
        let de = w.eta / n as f64;
        let sum: f64 = (0..n)
            .map(|i| pressure_gamma0_zero(&h, (i as f64 + 0.5) * de) * de)
            .sum();
        assert!(rel(w.elastic_energy_density(), sum) < 1e-8);
        // Below the Rayleigh-line energy rho0 v^2/2 = p_H eta/2 (the EOS is convex in eta).
        assert!(w.elastic_energy_density() < 0.5 * 1040.0 * 100.0 * 100.0);
        assert!((w.elastic_energy_density() / 1e6 - 4.8395).abs() < 5e-5);
    }

    /// The shocked volume against a direct numerical integral of eq. 10's integrand.
    #[test]
    fn shocked_volume_matches_quadrature() {
        let (a, w, vr) = (6e-3, 1647.0, 1823.25);
        for t in [0.3e-6, 1.0e-6, 3.0e-6, 4.0e-6, 7.0e-6] {
            let (rr, xs) = (vr * t, w * t);
            let n = 200_000;
            let dx = xs / n as f64;
            let quad: f64 = (0..n)
                .map(|i| {
                    let x = (i as f64 + 0.5) * dx;
                    let f = (a - (rr * rr - x * x).sqrt()).max(0.0);
                    PI * f * f * dx
                })
                .sum();
            let v = shocked_volume_flat_cylinder(a, w, vr, t);
            assert!(
                (v - quad).abs() < 1e-6 * quad.max(1e-12) + 1e-15,
                "{t}: {v} vs {quad}"
            );
        }
        // Closed at a/sqrt(vr^2 - w^2) and after.
        let t_close = a / (vr * vr - w * w).sqrt();
        assert_eq!(
            shocked_volume_flat_cylinder(a, w, vr, t_close * 1.0001),
            0.0
        );
        assert_eq!(shocked_volume_flat_cylinder(a, w, vr, 1.0), 0.0);
        assert!(shocked_volume_flat_cylinder(a, w, vr, t_close * 0.999) > 0.0);
    }

    /// E(0) = 0, E rises monotonically at first with the 1D slope `e pi a^2 Us`, peaks, and
    /// is gone when the release reaches the front on the axis.
    #[test]
    fn elastic_energy_limits() {
        let h = gelatine();
        let a = 6e-3;
        let w = WilbeckImpact::new(&h, 100.0);
        assert_eq!(elastic_energy_flat_cylinder(&h, 100.0, a, 0.0), 0.0);
        assert_eq!(elastic_energy_flat_cylinder(&h, 100.0, a, -1e-6), 0.0);
        assert_eq!(elastic_energy_flat_cylinder(&h, 0.0, a, 1e-6), 0.0);
        // Early: the swept unshocked volume pi a^2 Us t times the energy density.
        let t = 1e-9;
        let e1d = w.elastic_energy_density() * PI * a * a * w.shock_speed * t;
        assert!(rel(w.elastic_energy_flat_cylinder(a, t), e1d) < 1e-3);
        let (tp, ep) = w.elastic_energy_peak(a);
        let mut prev = 0.0;
        for i in 1..=100 {
            let e = w.elastic_energy_flat_cylinder(a, tp * i as f64 / 100.0);
            assert!(e > prev, "{i}");
            prev = e;
        }
        assert!(ep >= prev * (1.0 - 1e-12));
        for i in 1..=100 {
            let t = tp + (w.shocked_region_closes(a) - tp) * i as f64 / 100.0;
            let e = w.elastic_energy_flat_cylinder(a, t);
            assert!(e < prev, "{i}");
            prev = e;
        }
        assert_eq!(
            w.elastic_energy_flat_cylinder(a, 2.0 * w.shocked_region_closes(a)),
            0.0
        );
        // The peak comes before the end of the shock pressure on the wall.
        assert!(tp < w.shock_duration(a));
    }

    /// Seed 003 Fig. 15: flat cylinder r = 6 mm, l = 24 mm, 100 m/s, gelatine. Our analytic
    /// peak 0.5610 J at 1.332 us; the kinetic energy of the full cylinder is 14.11 J (the
    /// seed's 7.1 J is half of it). With the front at Us t instead: 0.6181 J at 1.392 us.
    #[test]
    fn fig15_peak() {
        let h = gelatine();
        let (a, l) = (6e-3, 24e-3);
        let w = WilbeckImpact::new(&h, 100.0);
        let (tp, ep) = w.elastic_energy_peak(a);
        assert!((ep - 0.5610).abs() < 5e-5, "{ep}");
        assert!((tp * 1e6 - 1.332).abs() < 5e-4, "{tp}");
        assert!((w.kinetic_energy_flat_cylinder(a, l) - 14.1145).abs() < 5e-4);
        assert!((w.shocked_region_closes(a) * 1e6 - 7.672).abs() < 5e-4);
        assert!((w.elastic_energy_flat_cylinder(a, w.shock_duration(a)) - 0.1602).abs() < 5e-5);
        // The other reading of eq. 9 (front at Us t), by brute force.
        let e_us = |t: f64| {
            w.elastic_energy_density()
                * shocked_volume_flat_cylinder(a, w.shock_speed, w.release_speed, t)
                / (1.0 - w.eta)
        };
        let peak_us = (1..20_000)
            .map(|i| e_us(i as f64 * 1e-10))
            .fold(0.0, f64::max);
        assert!((peak_us - 0.6181).abs() < 5e-5, "{peak_us}");
        // The free function agrees.
        assert_eq!(elastic_energy_peak_flat_cylinder(&h, 100.0, a), (tp, ep));
    }

    #[test]
    fn report_lists_the_numbers() {
        let w = WilbeckImpact::new(&gelatine(), 100.0);
        let text = format_wilbeck_report("gelatine", &w, Some(6e-3), Some(24e-3));
        for needle in [
            "181.69 MPa",
            "1747.00 m/s",
            "1823.25 m/s",
            "3.28 deg",
            "5.200 MPa",
            "3.291 us",
            "240.000 us",
            "80.000 us",
            "160.000 us",
            "0.5610 J",
            "14.1145 J",
        ] {
            assert!(text.contains(needle), "no `{needle}` in\n{text}");
        }
        // 11 radial rows, r/a = 0 ... 2.5, the cubic 0 from 1.75 on.
        let rows: Vec<&str> = text
            .lines()
            .filter(|l| l.trim_start().starts_with(|c: char| c.is_ascii_digit()))
            .collect();
        assert_eq!(rows.len(), 11, "{text}");
        assert!(rows[0].trim_start().starts_with("0.00"));
        assert!(rows[10].trim_start().starts_with("2.50"));
        assert!(rows[7].trim_end().ends_with("0.0000"), "{}", rows[7]);
        // Without radius or length: no durations, energies or table.
        let bare = format_wilbeck_report("gelatine", &w, None, None);
        assert!(bare.contains("181.69 MPa") && !bare.contains(" us") && !bare.contains("r/a"));
    }

    /// Cross-check against shared/tools/reference.py (`wilbeck`), run with python3 when both
    /// are there; otherwise the test says so and passes.
    #[test]
    fn matches_reference_py() {
        // HUGONIOT_REFERENCE_PY, or shared/ beside the checkout.
        let script = std::env::var_os("HUGONIOT_REFERENCE_PY")
            .map(std::path::PathBuf::from)
            .unwrap_or_else(|| {
                std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join("../../../shared/tools/reference.py")
            });
        if !script.exists() {
            eprintln!(
                "SKIPPED: no {} (set HUGONIOT_REFERENCE_PY to run this check)",
                script.display()
            );
            return;
        }
        for (v, a) in [(100.0, 6e-3), (75.0, 6e-3), (250.0, 25e-3)] {
            let out = std::process::Command::new("python3")
                .arg(&script)
                .args(["wilbeck", "--material", "1040,1570,1.77"])
                .arg(format!("--velocity={v}"))
                .arg(format!("--radius={a}"))
                .output();
            let out = match out {
                Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).into_owned(),
                Ok(o) => panic!(
                    "reference.py failed: {}",
                    String::from_utf8_lossy(&o.stderr)
                ),
                Err(e) => {
                    eprintln!("SKIPPED: cannot run python3 ({e})");
                    return;
                }
            };
            let value = |key: &str| -> f64 {
                out.lines()
                    .find_map(|l| l.strip_prefix(&format!("{key} = ")))
                    .unwrap_or_else(|| panic!("no `{key}` in\n{out}"))
                    .trim()
                    .parse()
                    .unwrap()
            };
            let w = WilbeckImpact::new(&gelatine(), v);
            // reference.py prints 6 significant digits.
            for (key, ours) in [
                ("p_H", w.pressure),
                ("U_s", w.shock_speed),
                ("release_speed", w.release_speed),
                ("steady_pressure", w.steady_pressure),
                ("critical_tilt_deg", w.critical_tilt_degrees()),
                ("shock_duration", w.shock_duration(a)),
            ] {
                assert!(
                    rel(ours, value(key)) < 5e-6,
                    "{v} m/s {key}: {ours} vs {out}"
                );
            }
        }
    }
}
