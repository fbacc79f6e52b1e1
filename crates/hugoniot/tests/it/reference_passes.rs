//! The fast pair passes against the slow, obvious reference (`hugoniot::physics::reference`):
//! from states a real evaluation builds (mid-impact, with strength, mirror-wall ghosts and
//! symmetry-plane ghosts, in 1D, 2D and 3D), the f64 passes on every instruction set the
//! CPU has, the fused passes and the single-precision passes must give the reference's
//! rates to their round-off. And the SWIFT-style pair test (Schaller et al. 2016's
//! symmetric-interaction check): for two particles, the force on i from j is minus the
//! force on j from i, bit for bit, on every path.

use crate::common::*;
use crate::vector_paths::paths;
use hugoniot::neighbors::NeighborList;
use hugoniot::particles::Particles;
use hugoniot::physics::isa::force_isa;
use hugoniot::physics::reference::{self, Captured, Pass1, Pass2};
use hugoniot::physics::{kinematics::kinematics, mixed, momentum_energy as me, Rates, SphParams};
use hugoniot::simulation::Simulation;

/// The largest |x - y| over the largest |x| (0 where both are all zero).
fn worst(x: &[f64], y: &[f64]) -> f64 {
    assert_eq!(x.len(), y.len(), "lengths differ");
    let s = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let d = x
        .iter()
        .zip(y)
        .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()));
    if s == 0.0 {
        assert_eq!(d, 0.0, "reference all zero, the fast path not");
        0.0
    } else {
        d / s
    }
}

fn flat<const N: usize>(v: &[[f64; N]]) -> Vec<f64> {
    v.iter().flatten().copied().collect()
}

fn flat2<const N: usize>(v: &[[[f64; N]; N]]) -> Vec<f64> {
    v.iter().flatten().flatten().copied().collect()
}

/// Advance `text` to `t`, then capture what the next evaluation's pass 2 gets.
fn state<const D: usize>(text: &str, t: f64) -> Captured<D> {
    let mut sim = Simulation::<D>::new(&load(text)).unwrap();
    // Pass 1 apart (the fused loop computes pass 1 otherwise), as every path is compared.
    sim.sph.set_fused_passes(false);
    advance_to(&mut sim, t);
    reference::arm_capture();
    sim.evaluate();
    reference::take_capture::<D>().expect("no pass 2 ran")
}

/// The rates of a fast path against the reference's, each field within `tol` of its
/// largest value: pass 1's of `got1`, pass 2's of `got`. Returns the worst.
#[allow(clippy::too_many_arguments)]
fn compare<const D: usize>(
    what: &str,
    got1: &Rates<D>,
    got: &Rates<D>,
    want1: &Pass1<D>,
    want2: &Pass2<D>,
    prm: &SphParams,
    walls: bool,
    tol: f64,
) -> f64 {
    let n = want2.acc.len();
    let mut fields = vec![
        ("acc", worst(&flat(&want2.acc), &flat(&got.acc[..n]))),
        ("de", worst(&want2.de, &got.de[..n])),
        ("max mu", worst(&want2.max_mu, &got.max_mu[..n])),
        ("drho", worst(&want1.drho, &got1.drho[..n])),
        (
            "grad v",
            worst(&flat2(&want1.grad_v), &flat2(&got1.grad_v[..n])),
        ),
    ];
    if prm.gradient_correction {
        let l: Vec<[[f64; D]; D]> = got1.half_correction[..n]
            .iter()
            .map(|s| hugoniot::math::sym_matrix::<D>(s).map(|r| r.map(|x| 2.0 * x)))
            .collect();
        fields.push(("correction", worst(&flat2(&want1.correction), &flat2(&l))));
    }
    if prm.summation_density {
        fields.push(("rho sum", worst(&want1.rho_sum, &got1.rho_sum[..n])));
    }
    if prm.xsph != 0.0 {
        fields.push((
            "xsph",
            worst(&flat(&want1.xsph_dv), &flat(&got1.xsph_dv[..n])),
        ));
    }
    if walls {
        let wall = worst(&flat(&want2.acc_wall), &flat(&got.acc_wall[..n]));
        let av = worst(&flat(&want2.acc_wall_av), &flat(&got.acc_wall_av[..n]));
        fields.push(("wall acc", wall));
        fields.push(("wall acc (viscous)", av));
    }
    let mut top = 0.0f64;
    for (field, w) in fields {
        println!("{what}, {field}: {w:.1e} of its largest value");
        assert!(
            w <= tol,
            "{what}, {field}: off by {w:.2e} of its largest value"
        );
        top = top.max(w);
    }
    top
}

/// Every fast path from the captured state `c` against the reference.
fn all_paths_against_reference<const D: usize>(name: &str, c: &Captured<D>) {
    let (p, nl) = (&c.particles, &c.neighbors);
    let n = c.rates.acc.len();
    assert!(
        p.len() > n || name.contains("no ghosts"),
        "{name}: no ghosts"
    );
    let walls = c.rates.wall_ghost_start != usize::MAX;
    if walls {
        // The wall's share must be there to be compared.
        let r2 = reference::pass2(p, nl, &c.params, &c.rates, n);
        assert!(
            r2.acc_wall.iter().flatten().any(|x| *x != 0.0),
            "{name}: no wall force"
        );
    }
    // The f64 passes apart, on every instruction set the CPU has.
    let prm = c.params;
    let (want1, want2) = (
        reference::pass1(p, nl, &prm, n),
        reference::pass2(p, nl, &prm, &c.rates, n),
    );
    assert!(
        want2.acc.iter().flatten().any(|x| *x != 0.0),
        "{name}: no force"
    );
    let mut f64_bits: Option<Rates<D>> = None;
    for isa in paths(name) {
        force_isa(Some(isa));
        let mut got1 = c.rates.clone();
        kinematics(p, nl, &prm, &mut got1);
        // Pass 2 from the captured pass-1 rates (their ghosts' correction mirrored), as the
        // reference's.
        let mut got = c.rates.clone();
        me::momentum_energy(p, nl, &prm, &mut got);
        force_isa(None);
        let what = format!("{name}, f64 on {}", isa.name());
        let w = compare(&what, &got1, &got, &want1, &want2, &prm, walls, 1e-12);
        assert!(
            w > 0.0,
            "{what}: the reference's bits: not two computations"
        );
        if let Some(b) = &f64_bits {
            assert_eq!(b.acc, got.acc, "{what}: not the bits of the baseline");
            assert_eq!(b.de, got.de, "{what}: not the bits of the baseline");
            assert_eq!(b.drho, got1.drho, "{what}: not the bits of the baseline");
        } else {
            got.drho = got1.drho;
            f64_bits = Some(got);
        }
    }
    // The fused passes, with what they allow (no correction, summation density, density
    // diffusion or artificial stress).
    let mut fp = prm;
    fp.gradient_correction = false;
    fp.summation_density = false;
    fp.density_diffusion = 0.0;
    fp.artificial_stress = None;
    fp.mixed = false;
    assert!(me::can_fuse(&fp));
    let (want1, want2) = (
        reference::pass1(p, nl, &fp, n),
        reference::pass2(p, nl, &fp, &c.rates, n),
    );
    for isa in paths(name) {
        force_isa(Some(isa));
        let mut got = c.rates.clone();
        me::fused_passes(p, nl, &fp, &mut got);
        force_isa(None);
        let what = format!("{name}, fused on {}", isa.name());
        compare(&what, &got, &got, &want1, &want2, &fp, walls, 1e-12);
    }
    // Single precision where it runs (the cubic spline, no switch, XSPH, summation density,
    // density diffusion or artificial stress).
    let mut sp = prm;
    sp.xsph = 0.0;
    sp.summation_density = false;
    sp.density_diffusion = 0.0;
    sp.artificial_stress = None;
    sp.mixed = true;
    if prm.kernel.kind == hugoniot::scenario::KernelKind::CubicSpline && p.av_alpha.is_empty() {
        let (want1, want2) = (
            reference::pass1(p, nl, &sp, n),
            reference::pass2(p, nl, &sp, &c.rates, n),
        );
        for isa in paths(name) {
            force_isa(Some(isa));
            let mut got1 = c.rates.clone();
            mixed::kinematics(p, nl, &sp, &mut got1);
            let mut got = c.rates.clone();
            mixed::momentum_energy(p, nl, &sp, &mut got);
            force_isa(None);
            let what = format!("{name}, mixed on {}", isa.name());
            let w = compare(&what, &got1, &got, &want1, &want2, &sp, walls, 1e-4);
            assert!(w > 1e-12, "{what}: f64's round-off, not f32's");
        }
    } else {
        println!("{name}: mixed: not run (its kernel or viscosity switch)");
    }
}

/// 1D: a copper flyer with strength onto an aluminium target backed by a mirror wall, the
/// gradient correction and the artificial stress on.
const PLATES_1D: &str = r#"
title = "1D plates on a mirror wall"
dimension = 1
[time]
end = 1.0e-6
cfl = 0.3
[sph]
kernel = "cubic_spline"
h_factor = 1.3
variable_h = true
viscosity = { alpha = 1.0, beta = 1.0, eta = 0.1 }
gradient_correction = true
artificial_stress = { epsilon = 0.3, n = 4 }
[materials.cu]
density = 8930.0
eos = { model = "mie_gruneisen", c0 = 3940.0, s = 1.489, gamma0 = 2.02 }
strength = { model = "elastic_perfectly_plastic", shear_modulus = 4.6e10, yield_stress = 1.2e8 }
[materials.al]
density = 2785.0
eos = { model = "mie_gruneisen", c0 = 5328.0, s = 1.338, gamma0 = 2.0 }
strength = { model = "elastic_perfectly_plastic", shear_modulus = 2.76e10, yield_stress = 2.9e8 }
[[bodies]]
name = "flyer"
material = "cu"
shape = { box = { min = [2.0e-3], max = [3.0e-3] } }
spacing = 2.5e-5
velocity = [-800.0]
[[bodies]]
name = "target"
material = "al"
shape = { box = { min = [1.25e-5], max = [2.0e-3] } }
spacing = 2.5e-5
[[walls]]
name = "wall"
point = [0.0]
normal = [1.0]
contact = { model = "mirror" }
[output]
directory = "unused"
"#;

#[test]
fn fast_passes_match_the_reference_in_1d_with_strength_and_a_mirror_wall() {
    let c = state::<1>(PLATES_1D, 1.5e-7);
    assert!(c.params.strength && c.params.artificial_stress.is_some());
    all_paths_against_reference("1D plates", &c);
}

#[test]
fn fast_passes_match_the_reference_in_2d_with_strength_xsph_and_a_mirror_wall() {
    let c = state::<2>(crate::vector_paths::BAR_2D, 2.0e-7);
    assert!(c.params.strength && c.params.gradient_correction && c.params.xsph != 0.0);
    all_paths_against_reference("2D bar", &c);
    // The same bar with the viscosity switch and summation density, and with density
    // diffusion (which diffuses the continuity density only).
    let bar = crate::vector_paths::BAR_2D;
    let switch = "eta = 0.1, switch = \"morris_monaghan\" }\ndensity = \"summation\"";
    let text = bar.replace("eta = 0.1 }", switch);
    assert_ne!(text, bar);
    let c = state::<2>(&text, 2.0e-7);
    assert!(c.params.summation_density);
    assert!(!c.particles.av_alpha.is_empty(), "no switch");
    all_paths_against_reference("2D bar, switch, summation density", &c);
    let text = bar.replace("eta = 0.1 }", "eta = 0.1 }\ndensity_diffusion = 0.1");
    let c = state::<2>(&text, 2.0e-7);
    assert!(c.params.density_diffusion > 0.0);
    all_paths_against_reference("2D bar, density diffusion", &c);
}

#[test]
fn fast_passes_match_the_reference_in_3d_with_symmetry_planes_and_walls() {
    // The bird (Wendland C2) on a mirror wall in its quarter: two symmetry planes.
    let c = state::<3>(crate::vector_paths::BIRD, 1.0e-6);
    assert!(c.particles.len() > 2 * c.rates.acc.len(), "few ghosts");
    all_paths_against_reference("3D bird", &c);
    // A sphere into a plate with strength and the correction (the cubic spline), no ghosts.
    let c = state::<3>(crate::vector_paths::IMPACT, 2.0e-7);
    assert!(c.params.strength && c.params.gradient_correction);
    all_paths_against_reference("3D impact, no ghosts", &c);
}

/// Two particles of different h, rho, c, p, stress, L, alpha and R, approaching, their
/// masses m and 2m (so that m_i a_i and m_j a_j round alike: doubling is exact).
fn pair_state<const D: usize>() -> (Particles<D>, NeighborList, Rates<D>, SphParams) {
    let mut p = Particles::<D>::default();
    let h = [1.0e-3, 1.13e-3];
    p.x = vec![
        [0.0; D],
        std::array::from_fn(|a| [0.91e-3, 0.37e-3, -0.23e-3][a]),
    ];
    p.v = vec![std::array::from_fn(|a| [40.0, -13.0, 7.0][a]), [-35.0; D]];
    p.mass = vec![1.7e-3, 2.0 * 1.7e-3];
    p.rho = vec![2785.0, 2911.3];
    p.h = h.to_vec();
    p.h0 = h.to_vec();
    p.pressure = vec![3.1e9, 2.2e9];
    p.sound_speed = vec![5328.0, 5511.7];
    p.stress_dev = vec![
        [1.1e8, -0.7e8, -0.4e8, 0.3e8, -0.2e8, 0.15e8],
        [-0.9e8, 0.5e8, 0.4e8, -0.6e8, 0.1e8, 0.25e8],
    ];
    p.av_alpha = vec![0.8, 0.35];
    p.material = vec![0, 0];
    p.body = vec![0, 1];
    p.e = vec![1e5, 2e5];
    for v in [
        &mut p.temperature,
        &mut p.plastic_strain,
        &mut p.plastic_strain_rate,
        &mut p.damage,
    ] {
        *v = vec![0.0; 2];
    }
    p.x_initial = p.x.clone();
    let nl = NeighborList::from_lists(&[vec![1], vec![0]]);
    let prm = SphParams {
        kernel: hugoniot::kernel::Kernel::new(hugoniot::scenario::KernelKind::CubicSpline, D),
        viscosity: hugoniot::scenario::Viscosity {
            alpha: 1.0,
            beta: 2.0,
            eta: 0.1,
            switch: hugoniot::scenario::ViscositySwitch::None,
        },
        xsph: 0.0,
        gradient_correction: true,
        summation_density: false,
        strength: true,
        artificial_stress: Some((0.3, 4.0)),
        h_factor: 1.3,
        density_diffusion: 0.0,
        mixed: false,
    };
    let mut rates = Rates::<D>::new(2, &prm);
    rates.half_correction = vec![
        [0.55, 0.48, 0.51, 0.02, -0.01, 0.015],
        [0.47, 0.53, 0.5, -0.03, 0.02, 0.01],
    ];
    rates.art_stress = vec![
        std::array::from_fn(|a| std::array::from_fn(|b| if a == b { -2.0 } else { 0.5 })),
        std::array::from_fn(|a| std::array::from_fn(|b| if a == b { -1.0 } else { -0.3 })),
    ];
    (p, nl, rates, prm)
}

/// m_0 a_0 = -m_1 a_1, bit for bit, from the rates of a two-particle pass 2.
fn antisymmetric<const D: usize>(what: &str, p: &Particles<D>, acc: &[[f64; D]]) {
    assert!(acc[0].iter().any(|x| *x != 0.0), "{what}: no force");
    for (a, (ai, aj)) in acc[0].iter().zip(&acc[1]).enumerate() {
        let (fi, fj) = (p.mass[0] * ai, p.mass[1] * aj);
        assert_eq!(
            fi.to_bits(),
            (-fj).to_bits(),
            "{what}, component {a}: {fi:e} against {:e}",
            -fj
        );
    }
}

fn pair_test<const D: usize>() {
    let (mut p, nl, rates, prm) = pair_state::<D>();
    // The reference's own pair term, both ways.
    let l: Vec<_> = rates
        .half_correction
        .iter()
        .map(|s| hugoniot::math::sym_matrix::<D>(s).map(|r| r.map(|x| 2.0 * x)))
        .collect();
    let (fij, ..) = reference::pair_term(&p, &prm, &l, &rates.art_stress, 0, 1);
    let (fji, ..) = reference::pair_term(&p, &prm, &l, &rates.art_stress, 1, 0);
    antisymmetric(&format!("{D}D reference"), &p, &[fij, fji]);
    // Every fast path: the options of each (the switch, the artificial stress and mixed
    // precision apart, as the fast paths take them).
    for switch in [true, false] {
        if !switch {
            p.av_alpha.clear();
        }
        for (art, mixed_p) in [(true, false), (false, false), (false, true)] {
            let mut prm = prm;
            if !art {
                prm.artificial_stress = None;
            }
            prm.mixed = mixed_p;
            if mixed_p && switch {
                continue;
            }
            for strength in [true, false] {
                prm.strength = strength;
                for isa in paths(&format!("{D}D pair")) {
                    force_isa(Some(isa));
                    let mut r = rates.clone();
                    if mixed_p {
                        mixed::momentum_energy(&p, &nl, &prm, &mut r);
                    } else {
                        me::momentum_energy(&p, &nl, &prm, &mut r);
                    }
                    force_isa(None);
                    let what = format!(
                        "{D}D pair on {}, switch {switch}, art. stress {art}, mixed {mixed_p}, strength {strength}",
                        isa.name()
                    );
                    antisymmetric(&what, &p, &r.acc);
                }
            }
        }
    }
}

#[test]
fn the_force_on_i_from_j_is_minus_the_force_on_j_from_i_bit_for_bit() {
    pair_test::<1>();
    pair_test::<2>();
    pair_test::<3>();
}

/// The piecewise kernels against the production ones (the shapes written another way):
/// the same values to round-off, and W normalised (a 1D quadrature).
#[test]
fn the_piecewise_kernels_are_the_production_ones() {
    for kind in [
        hugoniot::scenario::KernelKind::CubicSpline,
        hugoniot::scenario::KernelKind::WendlandC2,
        hugoniot::scenario::KernelKind::WendlandC4,
    ] {
        let k = hugoniot::kernel::Kernel::new(kind, 1);
        let h = 1.3e-3;
        let mut integral = 0.0;
        let steps = 20_000;
        let dr = 2.0 * h / steps as f64;
        for s in 0..steps {
            let r = (s as f64 + 0.5) * dr;
            let (w, dw) = reference::kernel::<1>(&k, r, h);
            assert!((w - k.w(r, h)).abs() <= 1e-12 * k.w(0.0, h), "{kind:?} W");
            assert!(
                (dw - k.dw_dr(r, h)).abs() <= 1e-12 * k.dw_dr(h, h).abs(),
                "{kind:?} dW/dr at {r}: {dw} against {}",
                k.dw_dr(r, h)
            );
            integral += 2.0 * w * dr;
        }
        assert!((integral - 1.0).abs() < 1e-6, "{kind:?}: {integral}");
        for d in [2usize, 3] {
            let k = hugoniot::kernel::Kernel::new(kind, d);
            for r in [0.0, 0.3 * h, h, 1.7 * h, 2.0 * h, 2.5 * h] {
                let (w, dw) = if d == 2 {
                    reference::kernel::<2>(&k, r, h)
                } else {
                    reference::kernel::<3>(&k, r, h)
                };
                assert!((w - k.w(r, h)).abs() <= 1e-12 * k.w(0.0, h));
                assert!((dw - k.dw_dr(r, h)).abs() <= 1e-12 * k.dw_dr(h, h).abs());
            }
        }
    }
}
