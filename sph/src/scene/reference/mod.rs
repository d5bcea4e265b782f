//! Analytic and published permeabilities for the scene geometries, in SI units (m²), for flow
//! along x driven by a uniform pressure gradient or body force (ground-truth.md §1–3).
//!
//! These tables are embedded here (not read from files) so tests depend on shipped code only;
//! each table cites its source row by row. The root crate's voxel generator may carry twins of
//! some values; they come from the same ground-truth files.

mod channels;
mod cylinder_arrays;
mod sphere_arrays;

pub use channels::{duct_box, plates_box, rectangular_duct_flux, tube_box};
pub use cylinder_arrays::square_cylinders_k_over_l2;
pub use sphere_arrays::sc_spheres_k_over_l2;
