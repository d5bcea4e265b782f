//! Reports people and machines read: JSON documents, Markdown pages, PNG plots.

pub mod network;
pub mod plots;
