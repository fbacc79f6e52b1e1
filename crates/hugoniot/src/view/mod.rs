//! `output.views`: pictures of the 3D scene at chosen times (docs/scenario.md `[output]`).
//!
//! At each view time the run records a [`View`] — the camera, every SPH particle's
//! position and speed, the finite-element bodies' exterior faces (failed elements left
//! out) and the walls' rectangles, mirrored across the symmetry planes so that a half
//! model shows the whole body — as `views/view_<name>_<time>.json`. The CLI draws each as
//! `plots/view_<name>_<time>.png`; the library only records (no plotting here).
//!
//! - `camera`: where `top`, `side` and a `direction` look from;
//! - `capture`: a `View` of a simulation, with the mirroring.

mod camera;
mod capture;

pub use camera::{camera, Camera};
pub use capture::capture;

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One recorded view (SI units: m, m/s, s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct View {
    /// The file label (`top`, `side`, or the entry's `name`).
    pub name: String,
    /// s.
    pub time: f64,
    /// Unit vectors: the viewing direction (into the screen), the screen's up and right
    /// (right = direction x up).
    pub direction: [f64; 3],
    pub up: [f64; 3],
    pub right: [f64; 3],
    /// How many symmetry planes the scene was mirrored across (each doubles it).
    pub mirrored: usize,
    /// m, the finest SPH body spacing (the dots' size); 0 without SPH bodies.
    pub spacing: f64,
    /// The particles' positions (m) and speeds |v| (m/s), mirror images included.
    pub points: Vec<[f32; 3]>,
    pub speeds: Vec<f32>,
    /// The FE bodies' exterior faces, four corners each (m), mirror images included.
    pub faces: Vec<[[f32; 3]; 4]>,
    /// The walls, each as its rectangle's four corners (m); an infinite wall is drawn
    /// over the scene's extent.
    pub walls: Vec<ViewWall>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViewWall {
    pub name: String,
    pub corners: [[f64; 3]; 4],
    /// false: an infinite plane, its rectangle only the scene's extent.
    pub bounded: bool,
}

/// The time in a file name: microseconds, up to three decimals (`5000us`, `12.5us`).
pub fn time_stamp(t: f64) -> String {
    let mut s = format!("{:.3}", t * 1e6);
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    format!("{s}us")
}

/// `view_<name>_<time>` (the JSON's and the PNG's stem).
pub fn file_stem(name: &str, time: f64) -> String {
    format!("view_{name}_{}", time_stamp(time))
}

impl View {
    /// `DIR/views/<stem>.json`.
    pub fn path_in(&self, dir: &Path) -> PathBuf {
        dir.join("views")
            .join(format!("{}.json", file_stem(&self.name, self.time)))
    }

    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let bytes = serde_json::to_vec(self).map_err(std::io::Error::other)?;
        crate::output::write_atomic(path, &bytes)
    }

    pub fn read(path: &Path) -> std::io::Result<View> {
        let bytes = std::fs::read(path).map_err(|e| crate::output::with_path(path, e))?;
        serde_json::from_slice(&bytes).map_err(|e| {
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("{}: {e}", path.display()),
            )
        })
    }
}

pub fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a` scaled to unit length (None when it is (nearly) zero).
pub(crate) fn unit(a: &[f64; 3]) -> Option<[f64; 3]> {
    let n = dot(a, a).sqrt();
    (n > 1e-12).then(|| a.map(|x| x / n))
}
