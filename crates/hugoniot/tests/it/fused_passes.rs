//! Pass 1 and pass 2 in one loop over the neighbours (`momentum_energy::fused_passes`),
//! where pass 2 reads nothing pass 1 writes: pass 2's results keep their bits, pass 1's
//! change by round-off only, a whole run follows the two separate passes to round-off, and
//! the bits do not depend on the thread count.

use crate::common::*;
use crate::sph_options::taylor_bar;
use hugoniot::simulation::Simulation;

/// Two identical simulations of `text`, advanced with the separate passes to `t`.
fn twins(text: &str, t: f64) -> (Simulation<2>, Simulation<2>) {
    let make = || {
        let mut s = Simulation::<2>::new(&load(text)).unwrap();
        s.sph.set_fused_passes(false);
        advance_to(&mut s, t);
        s
    };
    (make(), make())
}

fn flat<const N: usize>(v: &[[f64; N]]) -> Vec<f64> {
    v.iter().flatten().copied().collect()
}

fn grad(r: &hugoniot::physics::Rates<2>) -> Vec<f64> {
    r.grad_v.iter().flatten().flatten().copied().collect()
}

/// Mid-impact, bars with strength and XSPH: the rates of the fused loop against those of
/// the two passes, from the same state and lists. One bar into another (the lists with a
/// margin), and a bar on a mirror wall, whose lists hold the wall's ghosts and whose
/// contact force (`acc_wall`) comes out of pass 2 too.
#[test]
fn one_loop_gives_pass_2_bit_for_bit_and_pass_1_to_round_off() {
    let cases = [
        ("bar into bar", crate::resume::skin_bars()),
        ("mirror", taylor_bar(0.0, "mirror")),
    ];
    for (contact, text) in cases {
        let (mut fused, mut apart) = twins(&text, 1.5e-7);
        assert!(
            fused.sph.set_fused_passes(true),
            "{contact}: the bar can fuse"
        );
        fused.evaluate();
        apart.evaluate();
        let (a, b) = (&fused.sph.rates, &apart.sph.rates);
        assert_eq!(a.acc, b.acc, "{contact}: acc");
        assert_eq!(a.de, b.de, "{contact}: de");
        assert_eq!(a.max_mu, b.max_mu, "{contact}: max mu");
        assert_eq!(a.acc_wall, b.acc_wall, "{contact}: wall acc");
        assert_eq!(
            a.acc_wall_av, b.acc_wall_av,
            "{contact}: wall acc (viscous)"
        );
        if contact == "mirror" {
            assert!(
                a.acc_wall.iter().flatten().any(|x| *x != 0.0),
                "no wall force"
            );
        }
        let close = |what: &str, x: &[f64], y: &[f64]| {
            let s = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(s > 0.0, "{contact}, {what}: all zero");
            let worst = x
                .iter()
                .zip(y)
                .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()));
            assert!(
                worst <= 1e-13 * s,
                "{contact}, {what}: differs by {:.2e} of its largest value",
                worst / s
            );
            assert_eq!(x.len(), y.len());
        };
        close("drho", &a.drho, &b.drho);
        close("grad v", &grad(a), &grad(b));
        close("xsph", &flat(&a.xsph_dv), &flat(&b.xsph_dv));
        // Round-off, not the same arithmetic: the two are different computations.
        assert_ne!(a.drho, b.drho, "{contact}: pass 1 ran apart, not fused");
    }
}

/// The fused loop stays off where pass 2 reads pass 1 (the gradient correction, summation
/// density), whatever is asked.
#[test]
fn the_passes_stay_apart_where_pass_2_reads_pass_1() {
    let bar = taylor_bar(0.0, "repulsive");
    for (what, edit) in [
        (
            "gradient correction",
            "xsph = 0.5\ngradient_correction = true",
        ),
        ("summation density", "xsph = 0.5\ndensity = \"summation\""),
    ] {
        let text = bar.replace("xsph = 0.5", edit);
        assert_ne!(text, bar);
        let mut sim = Simulation::<2>::new(&load(&text)).unwrap();
        assert!(!sim.sph.fused_passes(), "{what}: fused by default");
        assert!(!sim.sph.set_fused_passes(true), "{what}: fused when asked");
    }
}

/// A whole impact (the bar into a second one, 300 steps) with the fused loop on 1 and on 2
/// threads: the same bits; and against the separate passes, the same state to round-off.
#[test]
fn fused_runs_keep_their_bits_across_threads_and_follow_the_two_passes() {
    let text = crate::resume::skin_bars();
    let run = |threads: usize, fused: bool| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut s = Simulation::<2>::new(&load(&text)).unwrap();
            assert_eq!(s.sph.set_fused_passes(fused), fused);
            advance_to(&mut s, 3.0e-7);
            s
        })
    };
    let (one, two, apart) = (run(1, true), run(2, true), run(1, false));
    assert_eq!(
        one.sph.particles.x, two.sph.particles.x,
        "positions, 1 and 2 threads"
    );
    assert_eq!(one.sph.particles.v, two.sph.particles.v, "velocities");
    assert_eq!(one.sph.particles.e, two.sph.particles.e, "energies");
    assert_eq!(
        one.sph.particles.stress_dev, two.sph.particles.stress_dev,
        "stress"
    );
    assert_eq!(one.steps, apart.steps);
    // The impact is at 3.5 GPa: the fields are far from 0, and round-off stays round-off
    // over 300 steps.
    let worst = |x: &[f64], y: &[f64]| {
        let s = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        x.iter()
            .zip(y)
            .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()))
            / s
    };
    let dv = worst(&flat(&one.sph.particles.v), &flat(&apart.sph.particles.v));
    let ds = worst(
        &flat(&one.sph.particles.stress_dev),
        &flat(&apart.sph.particles.stress_dev),
    );
    let de = worst(&one.sph.particles.e, &apart.sph.particles.e);
    println!("fused against apart after 300 steps: v {dv:.1e}, S {ds:.1e}, e {de:.1e}");
    assert!(
        dv > 0.0,
        "the two runs are the same bits: not two computations"
    );
    assert!(
        dv < 1e-9 && ds < 1e-9 && de < 1e-9,
        "v {dv:.1e}, S {ds:.1e}, e {de:.1e}"
    );
    let (ea, eb) = (one.energies(), apart.energies());
    println!("total energy: fused {:?}, apart {:?}", ea, eb);
}
