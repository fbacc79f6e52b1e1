//! Planar impedance match of a flyer on a target at rest (docs/theory.md section 12; e.g.
//! Meyers, "Dynamic Behavior of Materials", 1994, section 4.5). Both are described by linear
//! Us-up Hugoniots. The flyer moves at `v >= 0` in +x and hits the target at rest; after
//! impact both sides of the interface move at `u` (lab frame) with equal pressure:
//!
//! ```text
//! p_target(u) = p_flyer(v - u),   p(up) = rho0 (c0 + s up) up
//! => a u^2 + b u + c = 0,   a = rho_t s_t - rho_f s_f,
//!    b = rho_t c_t + rho_f c_f + 2 rho_f s_f v,   c = -rho_f (c_f + s_f v) v
//! u = -2c / (b + sqrt(b^2 - 4 a c))     (cancellation-free root, valid also for a = 0)
//! ```
//!
//! The target shock moves in +x at `Us_t = c_t + s_t u`; the flyer shock runs back into the
//! flyer at `Us_f = c_f + s_f (v - u)` relative to the unshocked flyer, i.e. at
//! `v - Us_f` in the lab frame (negative when it moves in -x).

use super::hugoniot::LinearHugoniot;

/// The shocked state after a planar flyer-target impact (SI units, lab frame with the
/// target at rest and the flyer moving in +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpedanceMatch {
    /// Flyer impact velocity v, m/s.
    pub impact_velocity: f64,
    /// Interface (contact) particle velocity u in the lab frame, m/s; also the target's
    /// particle-velocity jump.
    pub interface_velocity: f64,
    /// Flyer particle-velocity jump v - u, m/s.
    pub flyer_velocity_jump: f64,
    /// Shock pressure on both sides of the interface, Pa.
    pub pressure: f64,
    /// Target shock speed (relative to the target at rest = lab frame), m/s, moving in +x.
    pub target_shock_speed: f64,
    /// Flyer shock speed relative to the unshocked flyer material, m/s (into the flyer).
    pub flyer_shock_speed: f64,
    /// Flyer shock velocity in the lab frame, `v - Us_f`, m/s (signed, +x positive).
    pub flyer_shock_velocity_lab: f64,
    /// Shocked target density, kg/m^3.
    pub target_density: f64,
    /// Shocked flyer density, kg/m^3.
    pub flyer_density: f64,
}

/// Impedance match of `flyer` at velocity `v` (m/s, >= 0) on `target` at rest, in closed form
/// (module doc). Matches shared/tools/reference.py's bisection to round-off.
pub fn impedance_match(flyer: &LinearHugoniot, target: &LinearHugoniot, v: f64) -> ImpedanceMatch {
    let a = target.rho0 * target.s - flyer.rho0 * flyer.s;
    let b = target.rho0 * target.c0 + flyer.rho0 * flyer.c0 + 2.0 * flyer.rho0 * flyer.s * v;
    let c = -flyer.pressure(v);
    let u = -2.0 * c / (b + (b * b - 4.0 * a * c).sqrt());
    let w = v - u;
    let flyer_shock_speed = flyer.shock_speed(w);
    ImpedanceMatch {
        impact_velocity: v,
        interface_velocity: u,
        flyer_velocity_jump: w,
        pressure: target.pressure(u),
        target_shock_speed: target.shock_speed(u),
        flyer_shock_speed,
        flyer_shock_velocity_lab: v - flyer_shock_speed,
        target_density: target.density(u),
        flyer_density: flyer.density(w),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn al2024() -> LinearHugoniot {
        LinearHugoniot::new(2785.0, 5328.0, 1.338)
    }
    fn steel_v4() -> LinearHugoniot {
        LinearHugoniot::new(7830.0, 4578.0, 1.33)
    }
    fn wsa() -> LinearHugoniot {
        LinearHugoniot::new(17600.0, 4030.0, 1.24)
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    #[test]
    fn v1_symmetric_impact() {
        let m = impedance_match(&al2024(), &al2024(), 1000.0);
        assert!(rel(m.interface_velocity, 500.0) < 1e-15);
        assert!(rel(m.target_shock_speed, 5997.0) < 1e-15);
        assert!(rel(m.flyer_shock_speed, 5997.0) < 1e-15);
        assert!(rel(m.flyer_shock_velocity_lab, -4997.0) < 1e-15);
        assert!(rel(m.pressure, 8.350_822_5e9) < 1e-15);
        assert!((m.pressure / 1e9 - 8.3508).abs() < 5e-5);
        assert!(rel(m.target_density, m.flyer_density) < 1e-15);
        assert!((m.target_density - 3038.320).abs() < 1e-3);
        // Shock reaches the 5 mm flyer's rear face at 5 mm / 5997 m/s = 0.8338 us.
        assert!((5e-3 / m.flyer_shock_speed * 1e6 - 0.8338).abs() < 5e-5);
    }

    #[test]
    fn v4_steel_on_wsa() {
        let m = impedance_match(&steel_v4(), &wsa(), 565.0);
        assert!((m.interface_velocity - 195.2).abs() < 0.05);
        assert!((m.pressure / 1e9 - 14.68).abs() < 0.005);
        assert!(rel(m.pressure, steel_v4().pressure(m.flyer_velocity_jump)) < 1e-13);
        // Flyer rebound after release at first order: 2 u - v = -174.5 m/s.
        assert!((2.0 * m.interface_velocity - 565.0 + 174.548).abs() < 1e-3);
    }

    /// Constants from shared/tools/reference.py (200-step bisection), obtained with
    /// `python3 -c "import reference as r; print(repr(r.impedance_match(F, T, V)))"` in
    /// shared/tools; the printed form is
    /// `python3 reference.py impedance --flyer 7830,4578,1.33 --target 17600,4030,1.24 --velocity 565`
    /// -> interface velocity 195.2258 m/s, pressure 14.678754 GPa, target Us 4272.08 m/s,
    /// density 18442.800 kg/m^3; flyer jump 369.7742 m/s, Us 5069.80 m/s, density 8446.025.
    #[test]
    fn matches_reference_py() {
        let cases = [
            (al2024(), al2024(), 1000.0, 500.0, 8_350_822_500.0),
            (
                steel_v4(),
                wsa(),
                565.0,
                195.22577620493968,
                14678754229.69974,
            ),
            (
                LinearHugoniot::new(8930.0, 3940.0, 1.489),
                LinearHugoniot::new(2703.0, 5240.0, 1.4),
                2000.0,
                1382.2675212723639,
                26808382954.474937,
            ),
        ];
        for (f, t, v, u_ref, p_ref) in cases {
            let m = impedance_match(&f, &t, v);
            assert!(
                rel(m.interface_velocity, u_ref) < 1e-9,
                "{} vs {u_ref}",
                m.interface_velocity
            );
            assert!(rel(m.pressure, p_ref) < 1e-9, "{} vs {p_ref}", m.pressure);
        }
        let m = impedance_match(&steel_v4(), &wsa(), 565.0);
        assert!((m.target_shock_speed - 4272.08).abs() < 0.005);
        assert!((m.flyer_shock_speed - 5069.80).abs() < 0.005);
        assert!((m.target_density - 18442.800).abs() < 5e-4);
        assert!((m.flyer_density - 8446.025).abs() < 5e-4);
        assert!((m.flyer_velocity_jump - 369.7742).abs() < 5e-5);
    }

    #[test]
    fn pressure_balance_over_a_range() {
        for v in [0.0, 1.0, 300.0, 3000.0, 10_000.0] {
            for (f, t) in [(steel_v4(), wsa()), (wsa(), steel_v4()), (al2024(), wsa())] {
                let m = impedance_match(&f, &t, v);
                let pf = f.pressure(m.flyer_velocity_jump);
                assert!(
                    (m.pressure - pf).abs() <= 1e-12 * m.pressure.max(1.0),
                    "{v}"
                );
                assert!(m.interface_velocity >= 0.0 && m.interface_velocity <= v);
            }
        }
    }

    /// The slow, obvious reference: bisection on p_t(u) - p_f(v - u), as reference.py does.
    fn bisection(f: &LinearHugoniot, t: &LinearHugoniot, v: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, v);
        for _ in 0..200 {
            let u = 0.5 * (lo + hi);
            if t.pressure(u) > f.pressure(v - u) {
                hi = u;
            } else {
                lo = u;
            }
        }
        0.5 * (lo + hi)
    }

    proptest::proptest! {
        #[test]
        fn closed_form_matches_bisection(
            rf in 500.0..20_000.0f64, cf in 500.0..8_000.0f64, sf in 0.5..2.5f64,
            rt in 500.0..20_000.0f64, ct in 500.0..8_000.0f64, st in 0.5..2.5f64,
            v in 1.0..8_000.0f64,
        ) {
            let (f, t) = (LinearHugoniot::new(rf, cf, sf), LinearHugoniot::new(rt, ct, st));
            let m = impedance_match(&f, &t, v);
            let u_ref = bisection(&f, &t, v);
            proptest::prop_assert!(rel(m.interface_velocity, u_ref) < 1e-12, "{} vs {}", m.interface_velocity, u_ref);
            proptest::prop_assert!(rel(m.pressure, t.pressure(u_ref)) < 1e-12);
        }
    }
}
