//! Helpers shared by the native test files.

pub mod npy;
pub mod npz;
