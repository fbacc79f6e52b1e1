//! Steinberg-Guinan strength (Steinberg, Cochran & Guinan 1980) in a 1D plate impact: the
//! Hugoniot elastic limit follows Y(p). In uniaxial strain the precursor's stress at
//! yield is sigma_HEL = p_HEL + (2/3) Y(p_HEL); with Y rising with pressure the HEL of the
//! Steinberg-Guinan Al 2024-T4 is above that of the elastic-perfectly-plastic Al 2024-T4
//! with the same G0 and Y0, by what the model predicts.

use hugoniot::eos::Eos;
use hugoniot::material::library::lookup;
use hugoniot::strength::{SteinbergGuinan, Strength};

/// A symmetric 1D impact of `material` with `strength` (flyer 3 mm at 400 m/s, target
/// 10 mm), with a free-surface probe.
fn flyer_plate(strength: &str) -> String {
    format!(
        r#"
title = "1D flyer plate, Al 2024-T4"
dimension = 1
[time]
end = 2.0e-6
[sph]
variable_h = true
gradient_correction = true
[materials.al2024_t4_sg]
strength = {strength}
[[bodies]]
name = "flyer"
material = "al2024_t4_sg"
shape = {{ box = {{ min = [-3.0e-3], max = [0.0] }} }}
spacing = 1.0e-5
velocity = [400.0]
[[bodies]]
name = "target"
material = "al2024_t4_sg"
shape = {{ box = {{ min = [0.0], max = [10.0e-3] }} }}
spacing = 1.0e-5
[[probes]]
name = "free_surface"
at = [10.0e-3]
fields = ["velocity"]
[output]
plots = false
"#
    )
}

fn hel(text: &str) -> f64 {
    let loaded = hugoniot::scenario::parse(text, None).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let opts = hugoniot::run::RunOptions {
        output: Some(dir.path().to_path_buf()),
        ..Default::default()
    };
    let s = hugoniot::run::run(&loaded, &opts, &mut |_| {}).unwrap();
    s.metrics["probe.free_surface.hel"]
}

/// The HEL of uniaxial elastic loading to yield, integrated in small strain steps: the
/// deviator grows by dS_xx = -(4/3) G(p, eta) d eps, the pressure follows the EOS on the
/// energy path de = sigma_x d eps/rho0, and yield is where (3/2)|S_xx| = Y(p, eta)
/// (von Mises in uniaxial strain). Returns sigma_x = p + |S_xx| there, Pa.
fn predicted_hel(
    eos: &Eos,
    rho0: f64,
    g: impl Fn(f64, f64) -> f64,
    y: impl Fn(f64, f64) -> f64,
) -> f64 {
    let (mut eps, mut s, mut e, mut sigma) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let d = 1e-7;
    loop {
        let rho = rho0 / (1.0 - eps);
        let p = eos.pressure(rho0, rho, e);
        if 1.5 * s >= y(p, rho / rho0) {
            return sigma;
        }
        s += 4.0 / 3.0 * g(p, rho / rho0) * d;
        eps += d;
        let p_new = eos.pressure(rho0, rho0 / (1.0 - eps), e);
        let sigma_new = p_new + s;
        e += 0.5 * (sigma + sigma_new) * d / rho0;
        sigma = sigma_new;
    }
}

#[test]
fn steinberg_guinan_hel_follows_the_pressure_hardened_yield() {
    let m = lookup("al2024_t4_sg").unwrap();
    let Strength::SteinbergGuinan(sg) = m.strength else {
        panic!("al2024_t4_sg is not Steinberg-Guinan: {:?}", m.strength);
    };
    let SteinbergGuinan { g0, y0, .. } = sg;
    let epp = format!(
        "{{ model = \"elastic_perfectly_plastic\", shear_modulus = {g0:e}, yield_stress = {y0:e} }}"
    );
    let hel_epp = hel(&flyer_plate(&epp));
    let hel_sg = hel(&flyer_plate("{ model = \"steinberg_guinan\" }"));
    // The model's own HEL: at 293 K, zero plastic strain.
    let t = 293.0;
    let pred_sg = predicted_hel(
        &m.eos,
        m.density,
        |p, eta| sg.shear_modulus_of(eta, p, t),
        |p, eta| sg.yield_of(eta, p, t, 0.0),
    );
    let pred_epp = predicted_hel(&m.eos, m.density, |_, _| g0, |_, _| y0);
    let measured = hel_sg / hel_epp - 1.0;
    let predicted = pred_sg / pred_epp - 1.0;
    println!(
        "HEL: Steinberg-Guinan {:.4} GPa (model {:.4}), constant Y {:.4} GPa (model {:.4}); \
         SG above constant Y by {:+.2}% (model {:+.2}%)",
        hel_sg / 1e9,
        pred_sg / 1e9,
        hel_epp / 1e9,
        pred_epp / 1e9,
        measured * 100.0,
        predicted * 100.0
    );
    assert!(hel_sg > hel_epp, "{hel_sg} vs {hel_epp}");
    assert!(predicted > 0.0);
    // Both measured HELs against their models, and the difference against the model's.
    // The run's HEL is the acoustic rho0 C_L v_HEL/2 with C_L of G0; the Steinberg-Guinan
    // precursor runs with G(p), about 2% stiffer here, so that reading is about 0.4% low
    // (dC_L/C_L = (1/2) (4G/3)/(K + 4G/3) dG/G), a quarter of the predicted rise.
    assert!((hel_epp / pred_epp - 1.0).abs() < 0.02, "constant-Y HEL");
    assert!(
        (hel_sg / pred_sg - 1.0).abs() < 0.02,
        "Steinberg-Guinan HEL"
    );
    assert!(
        (measured - predicted).abs() < 0.25 * predicted,
        "HEL rise {:+.3}% vs the model's {:+.3}%",
        measured * 100.0,
        predicted * 100.0
    );
}
