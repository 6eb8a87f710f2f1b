//! Ultrasonic ranging: speed of sound, the HC-SR04 pair (seed 000) and the 3x3 TOF board (seed 003).

pub mod sonar;
pub mod sound;
pub mod tof;
