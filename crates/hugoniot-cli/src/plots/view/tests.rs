//! `output.views`: parsing, errors, the echo, the cameras, and a tiny run's pictures.

use hugoniot::run::{run, RunOptions};
use hugoniot::scenario::{self, ViewFrom};
use hugoniot::view::View;
use std::path::Path;

/// crates/hugoniot/tests/it/fe_scenario.rs's `DROP` (water on an FE plate), moving
/// sideways too, with a wall under the plate and the views `VIEWS`.
const DROP: &str = r#"title = "water on an ABS plate"
dimension = 3

[time]
end = 2.0e-6
output_every = 1.0e-6

[[bodies]]
name = "water"
material = "water"
shape = { box = { min = [0.0, 0.0, 0.0], max = [2.0e-3, 2.0e-3, 2.0e-3] } }
spacing = 5.0e-4
velocity = [5.0, 0.0, -20.0]

[[bodies]]
name = "plate"
material = "abs"
shape = { box = { min = [-1.0e-3, -1.0e-3, -1.0e-3], max = [3.0e-3, 3.0e-3, 0.0] } }
discretization = "fe_hex"
elements = { size = 5.0e-4 }

[[contacts]]
between = ["water", "plate"]

[[walls]]
name = "floor"
point = [1.0e-3, 1.0e-3, -1.0e-3]
normal = [0.0, 0.0, 1.0]
extent = [6.0e-3, 6.0e-3]

PLANES
[output]
plots = true
VIEWS
"#;

const VIEWS: &str = r#"views = [ { time = 1.0e-6, from = "side" }, { time = 2.0e-6, from = "top" },
  { time = 0.0, direction = [1.0, 1.0, -1.0], name = "oblique" } ]"#;

fn scenario_text(views: &str, planes: &str) -> String {
    DROP.replace("VIEWS", views).replace("PLANES", planes)
}

fn err(text: &str) -> scenario::ScenarioError {
    match scenario::parse(text, None) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e,
    }
}

#[test]
fn views_parse_echo_and_errors() {
    let loaded = scenario::parse(&scenario_text(VIEWS, ""), None).unwrap();
    let v = &loaded.scenario.output.views;
    assert_eq!(v.len(), 3);
    assert_eq!(
        (v[0].time, &v[0].from, v[0].name.as_str()),
        (1e-6, &ViewFrom::Side, "side")
    );
    assert_eq!(v[1].from, ViewFrom::Top);
    assert_eq!(v[2].name, "oblique");
    assert!(matches!(v[2].from, ViewFrom::Direction { up: None, .. }));
    let echo = scenario::to_toml(&loaded.scenario);
    let again = scenario::parse(&echo, None).unwrap();
    assert_eq!(again.scenario, loaded.scenario, "{echo}");

    let e = err(&scenario_text(
        r#"views = [ { time = 3.0e-6, from = "top" } ]"#,
        "",
    ));
    assert_eq!(e.key, "output.views[0].time", "{e}");
    assert!(e.to_string().contains("past the end"), "{e}");
    let e = err(&scenario_text(
        r#"views = [ { time = 1.0e-6, from = "top" }, { time = 1.0e-6, from = "sied" } ]"#,
        "",
    ));
    assert_eq!(e.key, "output.views[1].from", "{e}");
    assert!(e.to_string().contains("unknown value \"sied\""), "{e}");
    let e = err(&scenario_text(r#"views = [ { time = 1.0e-6 } ]"#, ""));
    assert_eq!(e.key, "output.views[0].from", "{e}");
    let e = err(&scenario_text(
        r#"views = [ { time = 1.0e-6, from = "top", direction = [0.0, 0.0, 1.0] } ]"#,
        "",
    ));
    assert_eq!(e.key, "output.views[0].direction", "{e}");
    let e = err(&scenario_text(
        r#"views = [ { time = 1.0e-6, direction = [0.0, 0.0, 1.0], up = [0.0, 0.0, 2.0] } ]"#,
        "",
    ));
    assert_eq!(e.key, "output.views[0].up", "{e}");
    let e = err(&scenario_text(
        r#"views = [ { time = 1.0e-6, from = "top" }, { time = 1.0e-6, from = "top" } ]"#,
        "",
    ));
    assert_eq!(e.key, "output.views[1].name", "{e}");
    let e = err(&scenario_text(
        r#"views = [ { time = 1.0e-6, from = "top", zoom = 2 } ]"#,
        "",
    ));
    assert_eq!(e.key, "output.views[0].zoom", "{e}");
}

#[test]
fn views_cameras_look_down_the_wall_and_across_the_incidence() {
    let loaded = scenario::parse(&scenario_text(VIEWS, ""), None).unwrap();
    let sc = &loaded.scenario;
    let top = hugoniot::view::camera(sc, &ViewFrom::Top);
    assert_eq!(top.direction, [0.0, 0.0, -1.0]);
    // The motion along the wall (+x) goes to the right in both pictures.
    assert_eq!(top.right, [1.0, 0.0, 0.0]);
    let side = hugoniot::view::camera(sc, &ViewFrom::Side);
    assert_eq!(side.up, [0.0, 0.0, 1.0]);
    assert_eq!(side.right, [1.0, 0.0, 0.0]);
    assert_eq!(side.direction[1].abs(), 1.0);
}

/// The PNG's width, height and whether it has more than one colour.
fn png_facts(path: &Path) -> (u32, u32, bool) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let px = info.color_type.samples();
    let data = &buf[..info.buffer_size()];
    let varied = data.chunks(px).any(|p| p != &data[..px]);
    (info.width, info.height, varied)
}

fn run_views(dir: &Path, planes: &str) -> Vec<View> {
    let loaded = scenario::parse(&scenario_text(VIEWS, planes), None).unwrap();
    let opts = RunOptions {
        output: Some(dir.to_path_buf()),
        ..Default::default()
    };
    run(&loaded, &opts, &mut |_| {}).unwrap();
    ["view_side_1us", "view_top_2us", "view_oblique_0us"]
        .iter()
        .map(|s| View::read(&dir.join("views").join(format!("{s}.json"))).unwrap())
        .collect()
}

#[test]
fn views_run_writes_pictures_and_mirrors_half_models() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = run_views(tmp.path(), "");
    assert_eq!(whole[0].time, 1e-6);
    assert_eq!(whole[1].time, 2e-6);
    assert_eq!(whole[0].mirrored, 0);
    assert_eq!(whole[0].points.len(), 64);
    assert!(!whole[0].faces.is_empty());
    assert_eq!(whole[0].walls.len(), 1);
    let written = super::super::plot_run(tmp.path(), &[]).unwrap();
    for stem in ["view_side_1us", "view_top_2us", "view_oblique_0us"] {
        let png = tmp.path().join("plots").join(format!("{stem}.png"));
        assert!(written.contains(&png), "{written:?}");
        assert_eq!(png_facts(&png), (1200, 800, true), "{}", png.display());
    }

    // The half model (y >= 0) mirrored across y = 0 shows the whole body: twice the
    // particles, and the plate's faces on the plane left out.
    let half = tempfile::tempdir().unwrap();
    let planes = "[[symmetry_planes]]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\n";
    let mirrored = run_views(half.path(), planes);
    assert_eq!(mirrored[0].mirrored, 1);
    assert_eq!(mirrored[0].points.len(), 2 * 64);
    let ys: Vec<f32> = mirrored[0].points.iter().map(|p| p[1]).collect();
    assert_eq!(ys.iter().filter(|&&y| y < 0.0).count(), 64);
    assert!(mirrored[0]
        .faces
        .iter()
        .all(|q| !q.iter().all(|c| c[1].abs() < 1e-9)));
}
