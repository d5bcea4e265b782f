//! Writers for files other programs open: VTK for ParaView.

pub mod vtk;
