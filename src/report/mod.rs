//! Reports people and machines read: JSON documents, Markdown pages, PNG plots.

pub mod breakthrough;
pub mod compare;
pub mod compare_solute;
pub mod extrapolated;
pub mod lbm;
pub mod network;
pub mod plots;
pub mod pores;
pub mod transport;
