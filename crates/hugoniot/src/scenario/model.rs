//! The validated, fully defaulted scenario: what the solver consumes. The parser in
//! `parse.rs` builds it from TOML text (with spans for errors); `echo.rs` writes it back
//! as TOML with every default filled in.

use crate::geometry::Shape;
use crate::material::Material;

#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    pub title: String,
    /// 1, 2 (plane strain, x-y) or 3.
    pub dimension: usize,
    pub time: TimeConfig,
    pub sph: SphConfig,
    /// Every material a body uses, resolved: library entries merged with `[materials.X]`
    /// overrides. Bodies refer to them by `Body::material` index.
    pub materials: Vec<Material>,
    pub bodies: Vec<Body>,
    pub walls: Vec<Wall>,
    /// `[[contacts]]`: penalty contact between an SPH and an FE body.
    pub contacts: Vec<BodyContact>,
    pub symmetry_planes: Vec<SymmetryPlane>,
    pub probes: Vec<Probe>,
    pub profiles: Vec<Profile>,
    pub output: OutputConfig,
}

#[derive(Debug, Clone, PartialEq)]
pub struct TimeConfig {
    /// s, required, > 0.
    pub end: f64,
    /// Courant number, default 0.3.
    pub cfl: f64,
    /// The finite elements' step factor on their critical step, default 0.9 (used only
    /// with finite-element bodies).
    pub element_cfl: f64,
    /// s, optional cap on the time step.
    pub dt_max: Option<f64>,
    /// s, snapshot cadence (default end/10).
    pub output_every: f64,
    /// s, cadence of history/probe rows; None = every step.
    pub history_every: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelKind {
    CubicSpline,
    WendlandC2,
    WendlandC4,
}

impl KernelKind {
    pub fn name(self) -> &'static str {
        match self {
            KernelKind::CubicSpline => "cubic_spline",
            KernelKind::WendlandC2 => "wendland_c2",
            KernelKind::WendlandC4 => "wendland_c4",
        }
    }
}

/// The arithmetic of the pair passes (`[sph] precision`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    /// Everything in f64 (the default).
    Double,
    /// The pair arithmetic of both passes in f32, the rest in f64 (`physics::mixed`).
    Mixed,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DensityMethod {
    Continuity,
    Summation,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Viscosity {
    /// Linear coefficient; with a switch, the largest alpha a particle can reach.
    pub alpha: f64,
    /// Quadratic coefficient; with a switch it is scaled by alpha_i / alpha.
    pub beta: f64,
    pub eta: f64,
    /// Per-particle alpha (default none: alpha everywhere).
    pub switch: ViscositySwitch,
}

/// Per-particle artificial viscosity coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViscositySwitch {
    /// alpha and beta everywhere.
    None,
    /// Morris & Monaghan (1997):
    /// d alpha_i/dt = -(alpha_i - alpha_min) / tau_i + max(-div v_i, 0) (alpha - alpha_i),
    /// tau_i = h_i / (decay c_i). alpha decays to alpha_min in smooth flow and rises in
    /// compression.
    MorrisMonaghan { alpha_min: f64, decay: f64 },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArtificialStress {
    pub epsilon: f64,
    pub n: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SphConfig {
    pub kernel: KernelKind,
    /// h0 = h_factor * spacing (default 1.2).
    pub h_factor: f64,
    /// default false.
    pub variable_h: bool,
    /// Clamp of h/h0 when variable_h (default [0.2, 2.0]).
    pub h_limits: [f64; 2],
    pub density: DensityMethod,
    /// default alpha = beta = 1, eta = 0.1.
    pub viscosity: Viscosity,
    /// XSPH factor, default 0.
    pub xsph: f64,
    /// None = off (default).
    pub artificial_stress: Option<ArtificialStress>,
    /// default false.
    pub gradient_correction: bool,
    /// Verlet skin of the neighbour search, fraction of the support (default 0.1; 0 = a
    /// new search every step). Changes the speed; the results only in round-off (the
    /// order of the sums).
    pub neighbour_skin: f64,
    /// delta of the density diffusion (Molteni & Colagrossi 2009), default 0 = off.
    pub density_diffusion: f64,
    /// The pair passes' arithmetic (default double).
    pub precision: Precision,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Rotation {
    pub axis: Vec<f64>,
    pub degrees: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub name: String,
    /// Index into `Scenario::materials`.
    pub material: usize,
    pub shape: Shape,
    /// m, > 0.
    pub spacing: f64,
    /// m/s, length = dimension (default zeros).
    pub velocity: Vec<f64>,
    /// rad/s about the body's centroid; 1 component in 2D, 3 in 3D, empty in 1D.
    pub angular_velocity: Vec<f64>,
    pub rotate: Option<Rotation>,
    /// m, length = dimension (default zeros).
    pub translate: Vec<f64>,
    /// K, default 293.
    pub temperature: f64,
    /// J/kg, default 0.
    pub internal_energy: f64,
    /// Lattice origin; default the shape's bounding-box minimum corner.
    pub lattice_origin: Option<Vec<f64>>,
    /// Particles (`"sph"`, the default) or 8-node hexahedra (`"fe_hex"`, 3D).
    pub discretization: Discretization,
}

/// How a body is discretised (`bodies.discretization`).
#[derive(Debug, Clone, PartialEq)]
pub enum Discretization {
    Sph,
    /// A structured hexahedral mesh of the shape (docs/theory.md section 15).
    FeHex(FeHex),
}

/// `discretization = "fe_hex"`: `elements = { layers, size }` (or a `mesh` file) and
/// `hourglass`.
#[derive(Debug, Clone, PartialEq)]
pub struct FeHex {
    /// Elements through a shell's wall (default 1).
    pub layers: usize,
    /// Target element edge, m (for a mesh file: the cube root of its mean element volume).
    pub size: f64,
    pub hourglass: crate::fe::Hourglass,
    /// The body's mesh read from a file (`bodies.mesh`) instead of meshing its shape.
    pub mesh: Option<MeshFile>,
    /// An element that inverts is eroded instead of stopping the run (LS-DYNA's
    /// `*CONTROL_TIMESTEP` ERODE = 1), default false.
    pub erode_inverted: bool,
}

/// `bodies.mesh = "FILE.msh"`: a Gmsh 4.1 mesh, read and checked when the scenario is.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshFile {
    /// The file, absolute (resolved against the scenario file's directory).
    pub path: std::path::PathBuf,
    /// Its hexahedra, in the file's coordinates (m).
    pub mesh: crate::fe::HexMesh,
}

/// `[[contacts]]`: penalty contact between an SPH body and an FE body
/// (docs/theory.md section 15.4).
#[derive(Debug, Clone, PartialEq)]
pub struct BodyContact {
    /// The two bodies (indices into `Scenario::bodies`): the SPH body then the FE body,
    /// or two FE bodies in the order written.
    pub between: [usize; 2],
    /// The penalty factor (default 0.1).
    pub stiffness: f64,
    /// The contact distance, m (default half the SPH body's spacing; between two FE
    /// bodies half the smaller element size).
    pub gap: f64,
    /// The Coulomb friction coefficient (default 0).
    pub friction: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactModel {
    Penalty,
    Repulsive,
    /// Mirror ghosts of the particles near the wall (a free-slip rigid wall that holds
    /// tension like a symmetry plane); an addition to docs/scenario.md's two models.
    Mirror,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Wall {
    pub name: String,
    pub point: Vec<f64>,
    pub normal: Vec<f64>,
    pub extent: Option<Vec<f64>>,
    pub contact: ContactModel,
    pub stiffness: f64,
    pub friction: f64,
    pub gauge_cell: Option<f64>,
    /// The gauged part of the wall, m (3D: two sides, 2D: one length; centred on the wall
    /// point); default the wall's extent.
    pub gauge_extent: Option<Vec<f64>>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SymmetryPlane {
    pub point: Vec<f64>,
    pub normal: Vec<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Follow {
    Particle,
    Point,
}

/// A field name as docs/scenario.md lists them. `Component(base, k)` is `velocity_x` etc.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    Pressure,
    Density,
    Position,
    Velocity,
    VelocityComponent(usize),
    PositionComponent(usize),
    InternalEnergy,
    Temperature,
    VonMises,
    PlasticStrain,
    Stress,
    SmoothingLength,
    Damage,
    Body,
}

impl Field {
    /// The name as written in a scenario.
    pub fn name(self) -> String {
        const AX: [&str; 3] = ["x", "y", "z"];
        match self {
            Field::Pressure => "pressure".into(),
            Field::Density => "density".into(),
            Field::Position => "position".into(),
            Field::Velocity => "velocity".into(),
            Field::VelocityComponent(k) => format!("velocity_{}", AX[k]),
            Field::PositionComponent(k) => format!("position_{}", AX[k]),
            Field::InternalEnergy => "internal_energy".into(),
            Field::Temperature => "temperature".into(),
            Field::VonMises => "von_mises".into(),
            Field::PlasticStrain => "plastic_strain".into(),
            Field::Stress => "stress".into(),
            Field::SmoothingLength => "smoothing_length".into(),
            Field::Damage => "damage".into(),
            Field::Body => "body".into(),
        }
    }

    /// Parse a field name; None if unknown.
    pub fn parse(s: &str) -> Option<Field> {
        Some(match s {
            "pressure" => Field::Pressure,
            "density" => Field::Density,
            "position" => Field::Position,
            "velocity" => Field::Velocity,
            "velocity_x" => Field::VelocityComponent(0),
            "velocity_y" => Field::VelocityComponent(1),
            "velocity_z" => Field::VelocityComponent(2),
            "position_x" => Field::PositionComponent(0),
            "position_y" => Field::PositionComponent(1),
            "position_z" => Field::PositionComponent(2),
            "internal_energy" => Field::InternalEnergy,
            "temperature" => Field::Temperature,
            "von_mises" => Field::VonMises,
            "plastic_strain" => Field::PlasticStrain,
            "stress" => Field::Stress,
            "smoothing_length" => Field::SmoothingLength,
            "damage" => Field::Damage,
            "body" => Field::Body,
            _ => return None,
        })
    }

    pub const ALL_NAMES: &'static [&'static str] = &[
        "pressure",
        "density",
        "position",
        "velocity",
        "velocity_x",
        "velocity_y",
        "velocity_z",
        "position_x",
        "position_y",
        "position_z",
        "internal_energy",
        "temperature",
        "von_mises",
        "plastic_strain",
        "stress",
        "smoothing_length",
        "damage",
        "body",
    ];
}

#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    pub name: String,
    pub at: Vec<f64>,
    pub follow: Follow,
    pub fields: Vec<Field>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    pub name: String,
    pub from: Vec<f64>,
    pub to: Vec<f64>,
    pub points: usize,
    pub fields: Vec<Field>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct OutputConfig {
    /// default `out/<file stem>`.
    pub directory: std::path::PathBuf,
    /// default ["pressure", "density", "velocity"].
    pub snapshot_fields: Vec<Field>,
    /// default true.
    pub plots: bool,
    /// `views`: pictures of the 3D scene at chosen times (default none).
    pub views: Vec<ViewSpec>,
}

/// One `output.views` entry: a picture of the scene at `time`, seen from `from`.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewSpec {
    /// s, in [0, time.end].
    pub time: f64,
    pub from: ViewFrom,
    /// The file name's label (default the `from` name, `view<i>` for a direction).
    pub name: String,
}

/// Where a view looks from.
#[derive(Debug, Clone, PartialEq)]
pub enum ViewFrom {
    /// Down onto the (first) wall, along minus its normal.
    Top,
    /// Along the in-wall axis perpendicular to the plane of incidence.
    Side,
    /// Along `direction`, with `up` (default the wall normal, or z) towards the top.
    Direction {
        direction: Vec<f64>,
        up: Option<Vec<f64>>,
    },
}

impl ViewFrom {
    pub fn name(&self) -> &'static str {
        match self {
            ViewFrom::Top => "top",
            ViewFrom::Side => "side",
            ViewFrom::Direction { .. } => "direction",
        }
    }
}
