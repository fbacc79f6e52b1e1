//! Finite-element bodies (docs/theory.md section 15): 8-node hexahedra with one-point
//! integration and Flanagan & Belytschko (1981) hourglass control, lumped nodal masses and
//! the same constitutive models as the particles (EOS, strength with the Jaumann rate,
//! failure, here as erosion).
//!
//! - `hex`: the element's geometry (uniform gradient, volume, hourglass shape vectors);
//! - `mesh`: hexahedral meshes (a box, a cubed-sphere shell), their check and exterior
//!   faces;
//! - `cylinder`: the O-grid mesh of a solid cylinder;
//! - `gmsh`: hexahedral meshes read from Gmsh 4.1 files;
//! - `body`: a body's nodes and elements and its explicit update.

pub mod body;
pub mod cylinder;
pub mod gmsh;
pub mod hex;
pub mod mesh;
pub mod output;

pub use body::{BulkViscosity, Element, ElementFailure, FeBody, Hourglass, HourglassModel};
pub use mesh::{HexMesh, MeshError};
