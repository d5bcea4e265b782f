//! `poresph compare` as a library: the pore network, the SPH particle model and the lattice
//! Boltzmann solve on one image, under one set of boundary conditions, side by side per axis:
//! permeability, wall and CPU time, size, each model's convergence in its own resolution, the
//! error of every model and resolution against the best reference available, and the two
//! direct models' throat-by-throat check of the network.
//!
//! Boundary conditions (all models): isobaric inlet and outlet faces and symmetry (free-slip)
//! lateral faces. The network has them by construction; SPH and the lattice Boltzmann solve
//! realise them on the image mirrored along the flow axis made periodic, with mirror lateral
//! faces ([`crate::hybrid::scene`]).
//!
//! One function per model ([`network_run`], [`sph_run`], [`lbm_run`]), one per axis that runs
//! the requested subset and scores it against the best reference ([`axis::compare_axis`]), and
//! one report type that holds any subset of them ([`crate::report::compare::CompareAxis`]).
//! With a solute ([`solute`]) each axis also carries the network's and SPH's breakthrough at
//! one Péclet number.

pub mod axis;
pub mod lbm_run;
pub mod network_run;
pub mod reference;
pub mod solute;
pub mod sph_run;

use serde::Serialize;

/// A model `compare` can run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// The pore network (`poresph network`).
    Network,
    /// SPH on the image (`poresph sph image`).
    Sph,
    /// The lattice Boltzmann Stokes solve (`poresph lbm`).
    Lbm,
}

impl Model {
    /// Name as on the command line and in the JSON.
    pub fn name(self) -> &'static str {
        match self {
            Model::Network => "network",
            Model::Sph => "sph",
            Model::Lbm => "lbm",
        }
    }
}

impl std::fmt::Display for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
