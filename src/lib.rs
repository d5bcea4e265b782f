//! poresph: flow and solute transport in the pore space of micro-CT images.
//!
//! This crate owns CT input (file formats), segmentation, the pipeline glue and reports.
//! The pore graph, network extraction and Darcy solve live in [`poresph_network`]; the particle
//! solver lives in [`poresph_sph`].

pub mod breakthrough;
pub mod cli;
pub mod comparison;
pub mod export;
pub mod generate;
pub mod hybrid;
pub mod io;
pub mod range;
pub mod report;
pub mod segment;
pub mod volume;

pub use poresph_network as network;
pub use poresph_sph as sph;
pub mod sph_io;
