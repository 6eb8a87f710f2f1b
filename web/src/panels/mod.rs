//! The live sensor panels.

pub mod sonar;
pub mod tof;
