//! cobotsense-core: everything cobotsense computes, as pure functions and types.
//!
//! No I/O, no threads, no platform APIs: the same code runs natively (bridge, offline CLI) and in the
//! browser (wasm32). `ARCHITECTURE.md` maps each feature to its module.

pub mod chart;
pub mod cloud;
pub mod experiments;
pub mod models;
pub mod names;
pub mod pipeline;
pub mod protocol;
pub mod rng;
pub mod safety;
pub mod serial;
pub(crate) mod shown;
pub mod sim;
pub(crate) mod truth;
pub mod ultrasonic;
pub mod vision;
pub mod worker_protocol;
