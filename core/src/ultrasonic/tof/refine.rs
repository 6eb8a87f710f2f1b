//! Least-squares refinement of `emitter_from_receiver` over all nine distances: Levenberg-Marquardt on
//! SE(3) (left perturbation R <- exp(ω)·R, t <- t + δ), analytic Jacobian, and the pose covariance.
//! Works for any layout, equilateral or not.

use nalgebra::{Isometry3, Matrix6, Rotation3, SMatrix, SVector, Translation3, Vector3, Vector6};

use super::geometry::{Layout, PAIRS};

type Jacobian = SMatrix<f64, PAIRS, 6>;

/// A refined pose and how well it fits.
#[derive(Debug, Clone)]
pub struct Refined {
    pub pose: Isometry3<f64>,
    /// Root mean square of the nine residuals |E_i - p_j| - L_ij, mm.
    pub rms_mm: f64,
    /// Covariance of (ω [rad], t [mm]) for independent distance errors of σ; `None` if singular.
    pub covariance: Option<Matrix6<f64>>,
    pub iterations: u32,
    pub converged: bool,
}

/// Residuals and (optionally) Jacobian at `pose`.
fn residuals(
    layout: &Layout,
    distances_mm: &[f64; PAIRS],
    pose: &Isometry3<f64>,
    jacobian: Option<&mut Jacobian>,
) -> SVector<f64, PAIRS> {
    let mut r = SVector::<f64, PAIRS>::zeros();
    let mut rows = jacobian;
    for i in 0..3 {
        for j in 0..3 {
            let k = i * 3 + j;
            let rotated: Vector3<f64> = pose.rotation * layout.receivers[j].coords;
            let between = rotated + pose.translation.vector - layout.emitters[i].coords;
            let length = between.norm();
            r[k] = length - distances_mm[k];
            if let Some(jac) = rows.as_deref_mut() {
                let unit = if length > 1e-12 {
                    between / length
                } else {
                    Vector3::z()
                };
                let by_rotation = rotated.cross(&unit);
                jac.fixed_view_mut::<1, 3>(k, 0)
                    .copy_from(&by_rotation.transpose());
                jac.fixed_view_mut::<1, 3>(k, 3).copy_from(&unit.transpose());
            }
        }
    }
    r
}

fn apply(pose: &Isometry3<f64>, step: &Vector6<f64>) -> Isometry3<f64> {
    let rotation =
        Rotation3::new(Vector3::new(step[0], step[1], step[2])) * pose.rotation.to_rotation_matrix();
    let translation = pose.translation.vector + Vector3::new(step[3], step[4], step[5]);
    Isometry3::from_parts(Translation3::from(translation), rotation.into())
}

/// Refines `initial` to the least-squares pose.
pub fn refine(layout: &Layout, distances_mm: &[f64; PAIRS], initial: Isometry3<f64>) -> Refined {
    const MAX_ITERATIONS: u32 = 30;
    // A step this small (mm, rad) no longer moves the pose measurably.
    const STEP_DONE: f64 = 1e-8;
    let mut pose = initial;
    let mut jacobian = Jacobian::zeros();
    let mut r = residuals(layout, distances_mm, &pose, Some(&mut jacobian));
    let mut cost = r.norm_squared();
    let mut damping = 1e-6;
    let mut iterations = 0;
    let mut converged = false;
    while iterations < MAX_ITERATIONS {
        iterations += 1;
        let normal = jacobian.transpose() * jacobian;
        let gradient = jacobian.transpose() * r;
        let mut damped = normal;
        for d in 0..6 {
            damped[(d, d)] += damping * normal[(d, d)].max(1e-9);
        }
        let Some(step) = damped.cholesky().map(|c| -c.solve(&gradient)) else {
            damping *= 10.0;
            continue;
        };
        let candidate = apply(&pose, &step);
        let mut candidate_jacobian = Jacobian::zeros();
        let candidate_r = residuals(layout, distances_mm, &candidate, Some(&mut candidate_jacobian));
        let candidate_cost = candidate_r.norm_squared();
        if candidate_cost <= cost {
            let improvement = cost - candidate_cost;
            pose = candidate;
            r = candidate_r;
            jacobian = candidate_jacobian;
            cost = candidate_cost;
            damping = (damping * 0.1).max(1e-12);
            if step.norm() < STEP_DONE || improvement <= 1e-12 * cost {
                converged = true;
                break;
            }
        } else {
            damping *= 10.0;
            // Round-off decides at this size: the minimum is found.
            if step.norm() < STEP_DONE || damping > 1e8 {
                // No step lowers the cost any more: a (local) minimum.
                converged = true;
                break;
            }
        }
    }
    let sigma2 = layout.distance_sigma_mm.powi(2);
    let covariance = (jacobian.transpose() * jacobian)
        .try_inverse()
        .map(|inverse| inverse * sigma2);
    Refined {
        pose,
        rms_mm: (cost / PAIRS as f64).sqrt(),
        covariance,
        iterations,
        converged,
    }
}

/// Root mean square residual of `pose` against the distances (mm).
pub fn rms_mm(layout: &Layout, distances_mm: &[f64; PAIRS], pose: &Isometry3<f64>) -> f64 {
    (residuals(layout, distances_mm, pose, None).norm_squared() / PAIRS as f64).sqrt()
}
