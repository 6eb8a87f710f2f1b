//! Solving a sequence three ways (the default correction, `--no-unwrap`, and the jump-free times as
//! the reference) and judging each row. Valid-and-wrong: valid, and its position more than three
//! sigmas (Mahalanobis, its own covariance at σ = 0.53 mm) from the jump-free solve, which is the
//! truth on noise-free rows and, with noise, the least-squares optimum the jump-free distances allow
//! (so that noise alone never counts as wrong).

use cobotsense_core::ultrasonic::tof::{Layout, TofFix, TofSolver};
use nalgebra::Isometry3;

use super::scenario::{Row, TEMP_C};

/// One row solved three ways.
pub struct Judged {
    pub row: Row,
    pub default: TofFix,
    pub no_unwrap: TofFix,
    pub reference: TofFix,
}

pub fn solve_all(layout: &Layout, rows: &[Row]) -> Vec<Judged> {
    let mut default = TofSolver::new(layout.clone(), true);
    let mut no_unwrap = TofSolver::new(layout.clone(), false);
    let mut reference = TofSolver::new(layout.clone(), false);
    rows.iter()
        .map(|row| Judged {
            default: default.solve_in_sequence(row.seq, &row.times_us, Some(TEMP_C), row.t_s),
            no_unwrap: no_unwrap.solve_in_sequence(row.seq, &row.times_us, Some(TEMP_C), row.t_s),
            reference: reference.solve_in_sequence(row.seq, &row.clean_times_us, Some(TEMP_C), row.t_s),
            row: row.clone(),
        })
        .collect()
}

pub fn position_error_mm(fix: &TofFix, truth: &Isometry3<f64>) -> Option<f64> {
    fix.emitter_from_receiver
        .map(|pose| (pose.translation.vector - truth.translation.vector).norm())
}

pub fn angle_error_deg(fix: &TofFix, truth: &Isometry3<f64>) -> Option<f64> {
    fix.emitter_from_receiver
        .map(|pose| pose.rotation.angle_to(&truth.rotation).to_degrees())
}

/// Valid, and more than three of its own sigmas from the jump-free solve (the truth when that is
/// not valid).
pub fn valid_and_wrong(fix: &TofFix, judged: &Judged) -> bool {
    let (true, Some(pose), Some(covariance)) = (fix.valid(), fix.emitter_from_receiver, fix.covariance)
    else {
        return false;
    };
    let reference = judged
        .reference
        .emitter_from_receiver
        .filter(|_| judged.reference.valid())
        .unwrap_or(judged.row.truth);
    let offset = pose.translation.vector - reference.translation.vector;
    let position_covariance = covariance.fixed_view::<3, 3>(3, 3).into_owned();
    position_covariance
        .try_inverse()
        .is_none_or(|inverse| (offset.transpose() * inverse * offset)[(0, 0)] > 9.0)
}

/// The same pose (1 µm, 1e-4°) or both without one.
pub fn same_pose(a: &TofFix, b: &TofFix) -> bool {
    match (a.emitter_from_receiver, b.emitter_from_receiver) {
        (Some(a), Some(b)) => {
            (a.translation.vector - b.translation.vector).norm() < 1e-3
                && a.rotation.angle_to(&b.rotation).to_degrees() < 1e-4
        }
        (None, None) => true,
        _ => false,
    }
}
