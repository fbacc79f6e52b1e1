//! The former home of the boundaries, kept as paths only: the symmetry planes are a ghost
//! source (`crate::ghosts::symmetry`), the rigid walls are contact (`crate::contact::walls`).

pub use crate::contact::walls;
pub use crate::ghosts::symmetry;
