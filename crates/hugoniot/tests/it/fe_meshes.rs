//! Finite-element meshes beyond the box and the shell: the O-grid cylinder and hexahedral
//! meshes imported from Gmsh 4.1 files (`bodies.mesh`), with the errors of each.

use super::fe_scenario::DROP;
use hugoniot::fe::HexMesh;
use hugoniot::scenario::{self, Discretization, ScenarioError};
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

/// The smallest det J at the corners of an element over its mean, from the corner
/// tetrahedra (the Jacobian at corner I is the triple product of its three edges).
fn corner_jacobians_positive(m: &HexMesh) -> bool {
    // Each corner's three neighbours, ordered so that the triple product is positive for
    // a right-handed element (`hex`'s node order).
    const NEIGHBOURS: [[usize; 3]; 8] = [
        [1, 3, 4],
        [2, 0, 5],
        [3, 1, 6],
        [0, 2, 7],
        [7, 5, 0],
        [4, 6, 1],
        [5, 7, 2],
        [6, 4, 3],
    ];
    (0..m.elements.len()).all(|e| {
        let x = m.element_nodes(e);
        NEIGHBOURS.iter().enumerate().all(|(i, nb)| {
            let d = nb.map(|k| std::array::from_fn::<f64, 3, _>(|a| x[k][a] - x[i][a]));
            let c = [
                d[0][1] * d[1][2] - d[0][2] * d[1][1],
                d[0][2] * d[1][0] - d[0][0] * d[1][2],
                d[0][0] * d[1][1] - d[0][1] * d[1][0],
            ];
            c[0] * d[2][0] + c[1] * d[2][1] + c[2] * d[2][2] > 0.0
        })
    })
}

#[test]
fn fe_cylinder_o_grid_is_valid_and_converges_to_its_volume() {
    let (r, l) = (0.01, 0.03);
    let exact = PI * r * r * l;
    let mut errors = Vec::new();
    for size in [4e-3, 2e-3, 1e-3] {
        let m = HexMesh::cylinder([0.1, -0.2, 0.3], [1.0, 2.0, -0.5], r, l, size);
        m.check().unwrap_or_else(|e| panic!("size {size}: {e}"));
        assert!(corner_jacobians_positive(&m), "size {size}");
        // Flat chords inscribed in the circle: a little under the exact volume.
        let v = m.volume();
        assert!(v < exact, "{v} vs {exact}");
        errors.push((exact - v) / exact);
        // Every node within the cylinder.
        let a = {
            let n = (1.0f64 + 4.0 + 0.25).sqrt();
            [1.0 / n, 2.0 / n, -0.5 / n]
        };
        for p in &m.nodes {
            let d: [f64; 3] = std::array::from_fn(|k| p[k] - [0.1, -0.2, 0.3][k]);
            let t: f64 = (0..3).map(|k| d[k] * a[k]).sum();
            let radial: f64 = (0..3)
                .map(|k| (d[k] - t * a[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(t > -1e-12 && t < l + 1e-12 && radial < r * (1.0 + 1e-12));
        }
    }
    // The error of the inscribed polygon falls as size^2.
    assert!(errors[0] < 0.05, "{errors:?}");
    assert!(errors[1] < 0.35 * errors[0], "{errors:?}");
    assert!(errors[2] < 0.35 * errors[1], "{errors:?}");
    // The smallest: one core element and a ring of four is still valid.
    let m = HexMesh::cylinder([0.0; 3], [0.0, 0.0, 1.0], 1.0, 1.0, 10.0);
    m.check().unwrap();
    assert_eq!(m.elements.len(), 5);
    assert!(corner_jacobians_positive(&m));
}

/// DROP with the plate as a cylinder (radius 2 mm, 1 mm thick, below the water).
fn cylinder_drop() -> String {
    DROP.replacen(
        "shape = { box = { min = [-1.0e-3, -1.0e-3, -1.0e-3], max = [3.0e-3, 3.0e-3, 0.0] } }",
        "shape = { cylinder = { base = [1.0e-3, 1.0e-3, -1.0e-3], axis = [0.0, 0.0, 1.0], \
         radius = 2.0e-3, length = 1.0e-3 } }",
        1,
    )
}

#[test]
fn fe_cylinder_body_parses_and_builds() {
    let text = cylinder_drop();
    assert!(text.contains("cylinder"));
    let loaded = scenario::parse(&text, None).unwrap_or_else(|e| panic!("{e}"));
    let echo = scenario::to_toml(&loaded.scenario);
    let again = scenario::parse(&echo, None).unwrap();
    assert_eq!(again.scenario.bodies, loaded.scenario.bodies);
    let sim = hugoniot::simulation::Simulation::<3>::new(&loaded).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sim.fe.len(), 1);
    let exact = PI * 4e-6 * 1e-3;
    let v: f64 = sim.fe[0].elements.iter().map(|e| e.volume).sum();
    assert!((v - exact).abs() < 0.03 * exact, "{v} vs {exact}");
}

/// A Gmsh 4.1 ASCII file of an `n` x `n` x `n` block of hexahedra of edge `h` (m) from
/// the origin, as Gmsh writes one: the nodes in two entity blocks (tags from `first` with
/// a step `step`: a step over 1 makes them sparse), the boundary's quadrilaterals (type 3)
/// and a point element (type 15) beside the hexahedra (type 5). `invert` mirrors the
/// element of that tag.
fn msh_block(n: usize, h: f64, first: usize, step: usize, invert: Option<usize>) -> String {
    let id = |i: usize, j: usize, k: usize| first + step * (i + (n + 1) * (j + (n + 1) * k));
    let count = (n + 1).pow(3);
    let mut s = String::from("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n");
    let _ = writeln!(s, "2 {count} {} {}", first, id(n, n, n));
    // The first node alone (a point entity), then the rest (the volume).
    let _ = writeln!(s, "0 1 0 1\n{first}\n0 0 0");
    let _ = writeln!(s, "3 1 0 {}", count - 1);
    let mut coords = String::new();
    for k in 0..=n {
        for j in 0..=n {
            for i in 0..=n {
                if (i, j, k) == (0, 0, 0) {
                    continue;
                }
                let _ = writeln!(s, "{}", id(i, j, k));
                let p = [i, j, k].map(|c| c as f64 * h);
                let _ = writeln!(coords, "{} {} {}", p[0], p[1], p[2]);
            }
        }
    }
    s.push_str(&coords);
    s.push_str("$EndNodes\n$Elements\n");
    let hexes = n * n * n;
    let quads = n * n;
    let _ = writeln!(s, "3 {} 1 {}", 1 + quads + hexes, 1 + quads + hexes);
    let _ = writeln!(s, "0 1 15 1\n1 {first}");
    let _ = writeln!(s, "2 1 3 {quads}");
    let mut tag = 2;
    for j in 0..n {
        for i in 0..n {
            let q = [
                id(i, j, 0),
                id(i, j + 1, 0),
                id(i + 1, j + 1, 0),
                id(i + 1, j, 0),
            ];
            let _ = writeln!(s, "{tag} {} {} {} {}", q[0], q[1], q[2], q[3]);
            tag += 1;
        }
    }
    let _ = writeln!(s, "3 1 5 {hexes}");
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let mut c = [
                    id(i, j, k),
                    id(i + 1, j, k),
                    id(i + 1, j + 1, k),
                    id(i, j + 1, k),
                    id(i, j, k + 1),
                    id(i + 1, j, k + 1),
                    id(i + 1, j + 1, k + 1),
                    id(i, j + 1, k + 1),
                ];
                if invert == Some(tag) {
                    c = [c[0], c[3], c[2], c[1], c[4], c[7], c[6], c[5]];
                }
                let list: Vec<String> = c.iter().map(|x| x.to_string()).collect();
                let _ = writeln!(s, "{tag} {}", list.join(" "));
                tag += 1;
            }
        }
    }
    s.push_str("$EndElements\n");
    s
}

/// DROP with the plate given by the mesh file `file` (as the scenario writes it).
fn mesh_drop(file: &str) -> String {
    let plate =
        "shape = { box = { min = [-1.0e-3, -1.0e-3, -1.0e-3], max = [3.0e-3, 3.0e-3, 0.0] } }\n";
    let elements = "elements = { size = 5.0e-4 }\n";
    assert_eq!(DROP.matches(plate).count(), 1);
    DROP.replacen(
        plate,
        &format!("mesh = \"{file}\"\ntranslate = [-1.0e-3, -1.0e-3, -2.0e-3]\n"),
        1,
    )
    .replacen(elements, "", 1)
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn load_err(path: &Path) -> ScenarioError {
    match scenario::load(path) {
        Ok(_) => panic!("expected an error for {}", path.display()),
        Err(e) => e,
    }
}

#[test]
fn fe_gmsh_file_gives_the_body() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("meshes")).unwrap();
    for (first, step) in [(1, 1), (7, 3)] {
        write(
            &dir.path().join("meshes"),
            "block.msh",
            &msh_block(4, 5e-4, first, step, None),
        );
        // The path resolves against the scenario file's directory.
        let file = write(dir.path(), "drop.toml", &mesh_drop("meshes/block.msh"));
        let loaded = scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
        let b = &loaded.scenario.bodies[1];
        let Discretization::FeHex(f) = &b.discretization else {
            panic!("not an FE body")
        };
        let m = &f.mesh.as_ref().unwrap().mesh;
        assert_eq!(m.elements.len(), 64);
        assert_eq!(m.nodes.len(), 125);
        assert!((m.volume() - 8e-9).abs() < 1e-20, "{}", m.volume());
        assert!((f.size - 5e-4).abs() < 1e-12, "{}", f.size);
        // The echo names the file (absolute) and parses to the same body.
        let echo = scenario::to_toml(&loaded.scenario);
        assert!(echo.contains("mesh = \""), "{echo}");
        assert!(!echo.contains("elements = {"), "{echo}");
        let again = scenario::parse(&echo, None).unwrap_or_else(|e| panic!("{e}\n{echo}"));
        assert_eq!(again.scenario.bodies, loaded.scenario.bodies);
        // The body is placed (translate) and set moving as a shape's is.
        let sim = hugoniot::simulation::Simulation::<3>::new(&loaded).unwrap();
        let fe = &sim.fe[0];
        assert_eq!(fe.len(), 125);
        let zmax = fe.x.iter().map(|p| p[2]).fold(f64::MIN, f64::max);
        assert!(zmax.abs() < 1e-15, "{zmax}");
    }
    // The committed example parses too.
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/meshes/plate.msh");
    let m = hugoniot::fe::gmsh::read(&example).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.elements.len(), 8 * 8 * 2);
    assert!((m.volume() - 4e-3 * 4e-3 * 1e-3).abs() < 1e-15);
}

#[test]
fn fe_gmsh_errors_name_the_key_and_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let scenario_at = |mesh: &str| write(dir.path(), "drop.toml", &mesh_drop(mesh));
    // No such file.
    let e = load_err(&scenario_at("nowhere.msh"));
    assert_eq!(e.key, "bodies[1].mesh", "{e}");
    assert!(e.to_string().contains("nowhere.msh"), "{e}");
    assert!(e.to_string().contains("cannot read"), "{e}");
    // A Gmsh 2 file.
    write(
        dir.path(),
        "old.msh",
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0 0\n$EndNodes\n",
    );
    let e = load_err(&scenario_at("old.msh"));
    assert_eq!(e.key, "bodies[1].mesh", "{e}");
    assert!(e.to_string().contains("old.msh"), "{e}");
    assert!(e.to_string().contains("Gmsh 2"), "{e}");
    // Garbage, and a 4.1 header over a broken body.
    write(
        dir.path(),
        "junk.msh",
        "solid plate\n  facet normal 0 0 1\n",
    );
    let e = load_err(&scenario_at("junk.msh"));
    assert_eq!(e.key, "bodies[1].mesh", "{e}");
    assert!(e.to_string().contains("not a Gmsh 4.1 mesh"), "{e}");
    let good = msh_block(2, 1e-3, 1, 1, None);
    write(dir.path(), "cut.msh", &good[..good.len() / 2]);
    let e = load_err(&scenario_at("cut.msh"));
    assert_eq!(e.key, "bodies[1].mesh", "{e}");
    assert!(e.to_string().contains("not a Gmsh 4.1 mesh"), "{e}");
    // No hexahedra: the same block with only its quadrilaterals and point.
    let flat = {
        let s = msh_block(1, 1e-3, 1, 1, None);
        let head = &s[..s.find("$Elements").unwrap()];
        format!("{head}$Elements\n1 1 1 1\n0 1 15 1\n1 1\n$EndElements\n")
    };
    write(dir.path(), "flat.msh", &flat);
    let e = load_err(&scenario_at("flat.msh"));
    assert_eq!(e.key, "bodies[1].mesh", "{e}");
    assert!(e.to_string().contains("no 8-node hexahedron"), "{e}");
    // An inverted element, named by its tag in the file (2 x 2 x 2: the hexahedra are
    // tags 6 to 13 after the point and the four quadrilaterals).
    write(dir.path(), "bad.msh", &msh_block(2, 1e-3, 1, 1, Some(9)));
    let e = load_err(&scenario_at("bad.msh"));
    assert_eq!(e.key, "bodies[1].mesh", "{e}");
    assert!(e.to_string().contains("hexahedron 9 is inverted"), "{e}");
    assert!(e.to_string().contains("bad.msh"), "{e}");
    // `mesh` with a shape, with elements, or on an SPH body.
    write(dir.path(), "ok.msh", &msh_block(2, 1e-3, 1, 1, None));
    let both = mesh_drop("ok.msh").replacen(
        "discretization = \"fe_hex\"",
        "discretization = \"fe_hex\"\nshape = { sphere = { center = [0, 0, 0], radius = 1e-3 } }",
        1,
    );
    let e = load_err(&write(dir.path(), "drop.toml", &both));
    assert_eq!(e.key, "bodies[1].mesh", "{e}");
    assert!(e.to_string().contains("not both"), "{e}");
    let sized = mesh_drop("ok.msh").replacen(
        "discretization = \"fe_hex\"",
        "discretization = \"fe_hex\"\nelements = { size = 1e-3 }",
        1,
    );
    let e = load_err(&write(dir.path(), "drop.toml", &sized));
    assert_eq!(e.key, "bodies[1].elements", "{e}");
    let sph = mesh_drop("ok.msh").replacen("discretization = \"fe_hex\"\n", "", 1);
    let e = load_err(&write(dir.path(), "drop.toml", &sph));
    assert_eq!(e.key, "bodies[1].mesh", "{e}");
    assert!(e.to_string().contains("finite-element"), "{e}");
}
