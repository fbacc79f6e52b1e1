//! Verification of the hexahedral element (docs/theory.md section 15, docs/validation.md):
//! the patch test, a rigid rotation, yield of one element, the first bending mode of a
//! cantilever and the breathing mode of a spherical shell, each against its analytic value.

use hugoniot::fe::{hex, BulkViscosity, FeBody, HexMesh, Hourglass, HourglassModel};
use hugoniot::material::library::lookup;
use hugoniot::material::{Failure, Material};
use hugoniot::strength::von_mises;

/// Seed 002's ABS (E 3.5 GPa, G 1.287 GPa, Y 50 MPa), without failure.
fn abs() -> Material {
    let mut m = lookup("abs").expect("abs in the library");
    m.failure = Failure::None;
    m
}

fn body(mesh: HexMesh, hourglass: Hourglass) -> FeBody {
    FeBody::new("b", abs(), mesh, 293.0, hourglass, BulkViscosity::default()).unwrap()
}

/// Moves the nodes to `next` over `dt` with the chord velocity (the half-step velocity of
/// that motion) and updates the elements.
fn prescribe(b: &mut FeBody, next: &[[f64; 3]], dt: f64) {
    for (n, p) in next.iter().enumerate() {
        b.v[n] = std::array::from_fn(|a| (p[a] - b.x[n][a]) / dt);
        b.x[n] = *p;
    }
    b.update(dt).unwrap();
}

#[test]
fn patch_test_on_a_distorted_mesh() {
    // 2 x 2 x 2 elements with the interior node and two surface nodes moved.
    let mut mesh = HexMesh::block([0.0; 3], [2e-3, 2e-3, 2e-3], [2, 2, 2]);
    let centre = 13; // (1, 1, 1) of the 3 x 3 x 3 nodes
    mesh.nodes[centre] = [1.23e-3, 0.81e-3, 1.17e-3];
    mesh.nodes[4][2] += 0.21e-3; // (1, 1, 0)
    mesh.nodes[10][0] -= 0.17e-3; // (1, 0, 1)
    mesh.check().unwrap();
    let mut b = body(mesh, Hourglass::default());
    // A uniform (linear) velocity field with stretch, shear and spin.
    let grad = [[1.0, 0.3, -0.2], [0.1, -0.5, 0.4], [-0.3, 0.2, 0.25]];
    // (Set as velocities, not as position differences, which would lose digits; a strain
    // of 1e-4, so that rho/rho0 - 1 keeps 12 digits.)
    let dt = 1e-4;
    for n in 0..b.len() {
        let x = b.x[n];
        b.v[n] = std::array::from_fn(|a| (0..3).map(|c| grad[a][c] * x[c]).sum::<f64>());
    }
    b.drift(dt);
    b.update(dt).unwrap();
    let first = b.elements[0];
    let scale = von_mises(&first.strength.stress_dev);
    assert!(scale > 0.0);
    for el in &b.elements {
        for k in 0..6 {
            let d = (el.strength.stress_dev[k] - first.strength.stress_dev[k]).abs();
            assert!(
                d < 1e-9 * scale,
                "stress differs by {d} Pa between elements"
            );
        }
        assert!((el.p - first.p).abs() < 1e-9 * scale);
        assert!(
            el.hourglass_work.abs() < 1e-20,
            "hourglass work {}",
            el.hourglass_work
        );
    }
    // A uniform stress leaves the interior node in equilibrium.
    let largest = b
        .elements
        .iter()
        .flat_map(|e| e.force.iter().flatten())
        .fold(0.0f64, |m, f| m.max(f.abs()));
    for a in 0..3 {
        assert!(
            b.force[centre][a].abs() < 1e-10 * largest,
            "interior node force {:?} against element forces of {largest} N",
            b.force[centre]
        );
    }
    assert!(b.hourglass_energy.abs() < 1e-20);
}

#[test]
fn rigid_rotation_of_ninety_degrees_leaves_no_stress() {
    let mesh = HexMesh::block([-1e-3, -2e-3, 0.0], [3e-3, 1e-3, 1e-3], [2, 1, 1]);
    let mut b = body(mesh, Hourglass::default());
    let x0 = b.x.clone();
    let steps = 500;
    let dt = 1e-6;
    let rotated = |t: f64| -> Vec<[f64; 3]> {
        let (s, c) = t.sin_cos();
        x0.iter()
            .map(|x| [c * x[0] - s * x[1], s * x[0] + c * x[1], x[2]])
            .collect()
    };
    for k in 1..=steps {
        prescribe(
            &mut b,
            &rotated(std::f64::consts::FRAC_PI_2 * k as f64 / steps as f64),
            dt,
        );
    }
    for el in &b.elements {
        let vm = von_mises(&el.strength.stress_dev);
        assert!(vm < 1e-3, "von Mises {vm} Pa after a rigid rotation");
        assert!(
            el.p.abs() < 1e-3,
            "pressure {} Pa after a rigid rotation",
            el.p
        );
        assert!(el.hourglass.iter().flatten().all(|q| q.abs() < 1e-12));
    }
    // A stressed element rotates its stress with it (the Jaumann rate is objective):
    // S_xx and S_yy trade places over 90 degrees about z.
    let mesh = HexMesh::block([0.0; 3], [1e-3; 3], [1, 1, 1]);
    let mut b = body(mesh, Hourglass::default());
    let s0 = [2e6, -1e6, -1e6, 0.0, 0.0, 0.0];
    b.elements[0].strength.stress_dev = s0;
    let x0 = b.x.clone();
    let steps = 2000;
    for k in 1..=steps {
        let t = std::f64::consts::FRAC_PI_2 * k as f64 / steps as f64;
        let (s, c) = t.sin_cos();
        let next: Vec<[f64; 3]> = x0
            .iter()
            .map(|x| [c * x[0] - s * x[1], s * x[0] + c * x[1], x[2]])
            .collect();
        prescribe(&mut b, &next, dt);
    }
    let s = b.elements[0].strength.stress_dev;
    assert!(
        (s[0] - s0[1]).abs() < 2e-3 * s0[0],
        "S_xx {} after the rotation",
        s[0]
    );
    assert!(
        (s[1] - s0[0]).abs() < 2e-3 * s0[0],
        "S_yy {} after the rotation",
        s[1]
    );
    assert!((s[2] - s0[2]).abs() < 1e-9 * s0[0]);
}

#[test]
fn single_element_yields_at_fifty_megapascal() {
    let mesh = HexMesh::block([0.0; 3], [1e-3; 3], [1, 1, 1]);
    let mut b = body(mesh, Hourglass::default());
    let g = 1.287e9;
    let rate = 100.0; // 1/s, isochoric stretch along x
    let dt = 1e-6;
    let x0 = b.x.clone();
    let mut vm_at_half_yield = None;
    let mut strain: f64 = 0.0;
    while strain < 0.03 {
        strain += rate * dt;
        // x = X exp(eps), y, z = Y exp(-eps/2): a constant true strain rate.
        let (fx, fy) = (strain.exp(), (-0.5 * strain).exp());
        let next: Vec<[f64; 3]> = x0
            .iter()
            .map(|x| [fx * x[0], fy * x[1], fy * x[2]])
            .collect();
        prescribe(&mut b, &next, dt);
        let vm = b.elements[0].von_mises();
        assert!(vm <= 50e6 * (1.0 + 1e-12), "von Mises {vm} above the yield");
        if vm_at_half_yield.is_none() && strain >= 0.5 * 50e6 / (3.0 * g) {
            vm_at_half_yield = Some((vm, strain));
        }
    }
    // Elastic: sigma_vm = 3 G eps (the equivalent strain of this stretch is eps).
    let (vm, eps) = vm_at_half_yield.unwrap();
    assert!(
        (vm / (3.0 * g * eps) - 1.0).abs() < 5e-3,
        "elastic slope {}",
        vm / eps
    );
    let el = b.elements[0];
    assert!(
        (el.von_mises() / 50e6 - 1.0).abs() < 1e-9,
        "flow stress {}",
        el.von_mises()
    );
    // The plastic strain: what is past the yield strain 50 MPa / 3G.
    let want = 0.03 - 50e6 / (3.0 * g);
    assert!(
        (el.strength.plastic_strain / want - 1.0).abs() < 0.02,
        "{}",
        el.strength.plastic_strain
    );
}

/// Advances a free body (held components stay zero) from a signal of zero; returns the
/// times at which `signal` changes sign, until `count` of them (T/2, T, ... for a
/// free vibration).
fn crossings(
    b: &mut FeBody,
    cfl: f64,
    count: usize,
    t_end: f64,
    signal: impl Fn(&FeBody) -> f64,
) -> Vec<f64> {
    let mut div = vec![0.0; b.elements.len()];
    let mut t = 0.0;
    let mut prev = signal(b);
    let mut times = Vec::new();
    while t < t_end && times.len() < count {
        let (dt, _) = b.stable_dt(cfl, &div);
        b.kick(dt);
        b.drift(dt);
        div = b.update(dt).unwrap();
        b.kick(dt);
        t += dt;
        let s = signal(b);
        if prev * s < 0.0 {
            times.push(t - dt * s / (s - prev));
        }
        prev = s;
    }
    times
}

/// The first bending frequency of the ABS cantilever (100 x 10 x 4 mm, clamped at x = 0,
/// bending through its 4 mm) with `layers` elements through the thickness, Hz.
fn cantilever_frequency(layers: usize) -> f64 {
    let (len, width, thick) = (0.1, 0.01, 0.004);
    let mesh = HexMesh::block([0.0; 3], [len, width, thick], [20, 2, layers]);
    let mut b = body(
        mesh,
        Hourglass {
            model: HourglassModel::Stiffness,
            coefficient: 0.05,
        },
    );
    // The first mode shape as the initial velocity (0.01 m/s at the tip).
    let bl: f64 = 1.875_104_068_711_961;
    let sigma = (bl.cosh() + bl.cos()) / (bl.sinh() + bl.sin());
    let shape = |x: f64| {
        let z = bl * x / len;
        (z.cosh() - z.cos()) - sigma * (z.sinh() - z.sin())
    };
    let tip = shape(len);
    for n in 0..b.len() {
        let x = b.x[n][0];
        if x < 1e-12 {
            b.fixed[n] = [true; 3];
        } else {
            b.v[n][2] = 0.01 * shape(x) / tip;
        }
    }
    let tips: Vec<usize> = (0..b.len()).filter(|&n| b.x[n][0] > len - 1e-9).collect();
    let z0: f64 = tips.iter().map(|&n| b.x[n][2]).sum::<f64>() / tips.len() as f64;
    let signal = |b: &FeBody| tips.iter().map(|&n| b.x[n][2]).sum::<f64>() / tips.len() as f64 - z0;
    // From zero: back through zero at T/2 and at T.
    let times = crossings(&mut b, 0.9, 2, 0.2, signal);
    assert!(times.len() == 2, "the tip did not swing back: {times:?}");
    1.0 / times[1]
}

#[test]
fn cantilever_bends_at_its_euler_bernoulli_frequency() {
    // f1 = (1.8751^2 / 2 pi) sqrt(E I / (rho A L^4)) with I / A = t^2 / 12.
    let (e, rho, len, t): (f64, f64, f64, f64) = (3.5e9, 1240.0, 0.1, 0.004);
    let f1 = 1.875_104_068_711_961f64.powi(2) / (2.0 * std::f64::consts::PI)
        * (e * t * t / (12.0 * rho)).sqrt()
        / (len * len);
    assert!((f1 - 108.5).abs() < 0.1, "{f1}");
    for layers in [1, 2, 4] {
        let f = cantilever_frequency(layers);
        eprintln!(
            "cantilever, {layers} layer(s): {f:.2} Hz against {f1:.2} Hz ({:+.2}%)",
            100.0 * (f / f1 - 1.0)
        );
        if layers == 4 {
            assert!((f / f1 - 1.0).abs() < 0.03, "{f} Hz against {f1} Hz");
        }
    }
}

#[test]
fn spherical_shell_breathes_at_its_membrane_frequency() {
    // f = sqrt(2E / (rho (1 - nu))) / (2 pi R), R the mid-surface radius.
    let (e, g, rho): (f64, f64, f64) = (3.5e9, 1.287e9, 1240.0);
    let nu = e / (2.0 * g) - 1.0;
    let (ri, ro) = (0.096, 0.1);
    let r = 0.5 * (ri + ro);
    let f0 = (2.0 * e / (rho * (1.0 - nu))).sqrt() / (2.0 * std::f64::consts::PI * r);
    let mesh = HexMesh::spherical_shell([0.0; 3], ri, ro, 1, 12);
    let mut b = body(mesh, Hourglass::default());
    for n in 0..b.len() {
        let x = b.x[n];
        let len = hex::dot(x, x).sqrt();
        b.v[n] = x.map(|c| 0.1 * c / len);
    }
    let radius =
        |b: &FeBody| b.x.iter().map(|x| hex::dot(*x, *x).sqrt()).sum::<f64>() / b.len() as f64;
    let r0 = radius(&b);
    let times = crossings(&mut b, 0.9, 2, 2e-3, |b| radius(b) - r0);
    assert!(times.len() == 2, "{times:?}");
    let f = 1.0 / times[1];
    eprintln!(
        "breathing mode: {f:.1} Hz against {f0:.1} Hz ({:+.2}%)",
        100.0 * (f / f0 - 1.0)
    );
    assert!((f / f0 - 1.0).abs() < 0.02, "{f} Hz against {f0} Hz");
}

#[test]
fn elements_past_the_tensile_strength_erode() {
    // An ABS bar (2 x 2 x 8 mm) held laterally (uniaxial strain: in uniaxial stress the
    // 50 MPa yield caps the largest principal stress at the 50 MPa tensile strength),
    // stretched by a linear velocity field, +-25 m/s at its free ends: the tension passes
    // the tensile strength within about 1 us, before the ends' release reaches the middle.
    let mesh = HexMesh::block([0.0; 3], [2e-3, 2e-3, 8e-3], [4, 4, 16]);
    let material = lookup("abs").unwrap(); // max_principal_stress, 50 MPa
    let mut b = FeBody::new(
        "bar",
        material,
        mesh,
        293.0,
        Hourglass::default(),
        BulkViscosity::default(),
    )
    .unwrap();
    for n in 0..b.len() {
        b.v[n][2] = 25.0 * (b.x[n][2] - 4e-3) / 4e-3;
        b.fixed[n] = [true, true, false];
    }
    let mass0: f64 = b.mass.iter().sum();
    let momentum = |b: &FeBody| -> f64 { (0..b.len()).map(|n| b.mass[n] * b.v[n][2]).sum() };
    let p0 = momentum(&b);
    let faces0: std::collections::HashSet<(u32, u8)> =
        b.mesh.exterior_faces(&[]).into_iter().collect();
    let mut div = vec![0.0; b.elements.len()];
    let mut t = 0.0;
    while t < 3e-6 {
        let (dt, _) = b.stable_dt(0.5, &div);
        b.kick(dt);
        b.drift(dt);
        div = b.update(dt).unwrap();
        b.kick(dt);
        t += dt;
    }
    let failed = b.failed();
    assert!(failed > 0, "no element failed");
    for el in b.elements.iter().filter(|e| !e.alive()) {
        assert!(
            el.failed_at > 0.0 && el.failed_at <= t + 1e-15,
            "{}",
            el.failed_at
        );
        assert_eq!(
            el.force, [[0.0; 3]; 8],
            "an eroded element still pushes its nodes"
        );
        assert_eq!(el.strength.stress_dev, [0.0; 6]);
    }
    // The nodes keep their mass; momentum is conserved; the eroded elements' neighbours
    // have exterior faces now.
    assert_eq!(b.mass.iter().sum::<f64>(), mass0);
    assert!((momentum(&b) - p0).abs() < 1e-12 * b.mass.iter().sum::<f64>() * 25.0);
    let alive: Vec<bool> = b.elements.iter().map(|e| e.alive()).collect();
    // Faces of surviving elements that were inside the bar are on its surface now.
    let exposed = b
        .mesh
        .exterior_faces(&alive)
        .into_iter()
        .filter(|f| !faces0.contains(f))
        .count();
    let layers: std::collections::BTreeSet<usize> = (0..b.elements.len())
        .filter(|&k| !alive[k])
        .map(|k| k / 16)
        .collect();
    eprintln!("{failed} eroded in layers {layers:?}; {exposed} faces exposed");
    // The tension is uniform across the bar: whole layers erode, contiguous ones, and the
    // 4 x 4 faces on each side of the gap are the new surface.
    assert_eq!(failed, 16 * layers.len(), "partial layers eroded");
    let (lo, hi) = (*layers.first().unwrap(), *layers.last().unwrap());
    assert_eq!(
        hi - lo + 1,
        layers.len(),
        "the eroded layers are not contiguous"
    );
    assert_eq!(exposed, 32, "the faces around the gap");
    eprintln!(
        "{failed} of {} elements eroded by {:.2} us",
        b.elements.len(),
        t * 1e6
    );
}

#[test]
fn an_element_erodes_when_its_plastic_strain_reaches_the_failure_strain() {
    // The isochoric stretch of the yield test: the plastic strain is eps - Y / 3G past
    // the yield strain Y / 3G = 1.295e-2; with failure_strain 1e-2 the element erodes
    // at eps = 2.295e-2, not before.
    use hugoniot::failure::plastic_strain::PlasticStrain;
    let limit = 1e-2;
    let mut m = abs();
    m.failure = Failure::PlasticStrain(PlasticStrain {
        failure_strain: limit,
    });
    let mesh = HexMesh::block([0.0; 3], [1e-3; 3], [1, 1, 1]);
    let mut b = FeBody::new(
        "b",
        m,
        mesh,
        293.0,
        Hourglass::default(),
        BulkViscosity::default(),
    )
    .unwrap();
    let (g, rate, dt) = (1.287e9, 100.0, 1e-6);
    let x0 = b.x.clone();
    let mut strain: f64 = 0.0;
    let mut eroded_at = None;
    while strain < 0.03 {
        let before = b.elements[0].strength.plastic_strain;
        strain += rate * dt;
        let (fx, fy) = (strain.exp(), (-0.5 * strain).exp());
        let next: Vec<[f64; 3]> = x0
            .iter()
            .map(|x| [fx * x[0], fy * x[1], fy * x[2]])
            .collect();
        prescribe(&mut b, &next, dt);
        let el = b.elements[0];
        if el.alive() {
            assert!(
                el.strength.plastic_strain < limit,
                "intact at eps_p = {}",
                el.strength.plastic_strain
            );
        } else if eroded_at.is_none() {
            // It fails in the step that takes the plastic strain past the limit.
            assert!(before < limit && el.strength.plastic_strain >= limit);
            assert_eq!(el.force, [[0.0; 3]; 8]);
            assert_eq!(el.strength.stress_dev, [0.0; 6]);
            assert!((el.failed_at - b.time).abs() < 1e-18);
            eroded_at = Some(strain);
        }
    }
    let eps = eroded_at.expect("the element did not erode");
    let want = limit + 50e6 / (3.0 * g);
    eprintln!("eroded at eps = {eps:.5} against {want:.5}");
    assert!(
        (eps - want).abs() < 2.0 * rate * dt + 2e-4,
        "{eps} against {want}"
    );
    assert_eq!(b.failed(), 1);
}
