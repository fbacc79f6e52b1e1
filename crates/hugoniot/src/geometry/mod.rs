//! Shapes, the lattice fill and body transforms.
//!
//! Conventions used throughout this module:
//! - Points are `[f64; 3]` whatever the dimension; the components at and beyond `dim` are
//!   zero (and are ignored by every predicate).
//! - `dim` is the scenario's dimension, 1, 2 or 3. Vectors stored in a [`Shape`] have
//!   `dim` components (checked by the scenario validator); a missing component reads as 0.
//!
//! The pieces, in the order a body is set up (docs/scenario.md `[[bodies]]`):
//! 1. [`lattice_fill`]: cubic (square in 2D) lattice sites `origin + (i + 1/2) spacing`
//!    covering the shape's [`Shape::bounding_box`], kept where [`Shape::contains`].
//! 2. [`transform_points`]: rotation about the centroid, then translation.
//! 3. [`rigid_velocity`]: the `angular_velocity` part of each particle's initial velocity.

mod lattice;
mod shapes;
mod transform;

pub use lattice::{block_order, lattice_axis_range, lattice_fill, BLOCK_SPACINGS};
pub use transform::{
    centroid, rigid_velocity, rotate_points, rotation_valid_in_2d, transform_points,
};

/// A body's shape (docs/scenario.md `[[bodies]] shape`). Coordinates in m; vectors have the
/// scenario's dimension (checked by the scenario validator).
///
/// Membership rules ([`Shape::contains`]):
/// - `Box`: half-open, `min <= x < max` in each of the first `dim` components, so two boxes
///   that share a face never both hold a lattice site on it.
/// - `Sphere`: closed ball `|x - center| <= radius` (a disc in 2D, a segment in 1D).
/// - `Cylinder`: with `a` the normalised axis and `t = (x - base) . a`,
///   `0 <= t <= length` and `|x - base - t a| <= radius` (in 2D this is a rectangle).
/// - `Capsule`: `length` is the overall length including both hemispherical ends; the points
///   within `radius` of the segment from `base + radius a` to `base + (length - radius) a`.
///   When `length < 2 radius` the segment degenerates to its midpoint `base + length/2 a` and
///   the capsule is a sphere of `radius` there (the validator should reject such input).
/// - `Shell`: `outer_radius - thickness <= |x - center| <= outer_radius` (a ring in 2D).
/// - `Union`: inside any member (empty union: nothing).
/// - `Difference`: inside the first member and outside all the others (empty: nothing).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    Box {
        min: Vec<f64>,
        max: Vec<f64>,
    },
    Sphere {
        center: Vec<f64>,
        radius: f64,
    },
    Cylinder {
        base: Vec<f64>,
        axis: Vec<f64>,
        radius: f64,
        length: f64,
    },
    Capsule {
        base: Vec<f64>,
        axis: Vec<f64>,
        radius: f64,
        length: f64,
    },
    Shell {
        center: Vec<f64>,
        outer_radius: f64,
        thickness: f64,
    },
    Union(Vec<Shape>),
    Difference(Vec<Shape>),
}
