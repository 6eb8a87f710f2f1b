//! The live sensor panels.

pub mod experiments;
pub mod safety;
pub mod sonar;
pub mod tof;
