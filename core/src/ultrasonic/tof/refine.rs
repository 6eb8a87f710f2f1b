//! Least-squares refinement of `emitter_from_receiver` over all nine distances: damped Newton on SE(3)
//! (left perturbation R <- exp(ω)·R, t <- t + δ), analytic Jacobian and Hessian, and the pose covariance.
//! Works for any layout, equilateral or not.
//!
//! Why Newton and not Gauss-Newton: a 48 mm board seen from 400 mm leaves the sideways shift and the
//! tilt nearly interchangeable, so JᵀJ is ill-conditioned and Gauss-Newton's neglected Σ r·∇²r term
//! (residuals of ~0.5 mm) makes it converge only linearly (ratio ~0.2 per iteration, 7-19 iterations).
//! With the exact Hessian it converges quadratically in 3-4.

use nalgebra::{Isometry3, Matrix3, Matrix6, Rotation3, SMatrix, SVector, Translation3, Vector3, Vector6};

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
    residuals_and_curvature(layout, distances_mm, pose, jacobian, None)
}

/// Residuals, and optionally the Jacobian and Σ r_k·∇²r_k (the second-order part of the Hessian).
fn residuals_and_curvature(
    layout: &Layout,
    distances_mm: &[f64; PAIRS],
    pose: &Isometry3<f64>,
    jacobian: Option<&mut Jacobian>,
    mut curvature: Option<&mut Matrix6<f64>>,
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
            if let Some(sum) = curvature.as_deref_mut()
                && length > 1e-12
            {
                let unit = between / length;
                let by_rotation = rotated.cross(&unit);
                let row = Vector6::new(
                    by_rotation.x,
                    by_rotation.y,
                    by_rotation.z,
                    unit.x,
                    unit.y,
                    unit.z,
                );
                *sum += distance_hessian(&rotated, &unit, length, &row) * r[k];
            }
        }
    }
    r
}

/// ∇² of |exp(ω)·a + t - e| at (ω, δ) = 0, with `unit` the direction of the difference, `length` its
/// norm and `row` its gradient (a × û, û): with G = ∂p/∂(ω, δ) = [-[a]×, I], the projector part is
/// Gᵀ(I - ûûᵀ)G/|q| = (GᵀG - row·rowᵀ)/|q|, plus the rotation's own curvature û·(ω×(ω×a)).
fn distance_hessian(a: &Vector3<f64>, unit: &Vector3<f64>, length: f64, row: &Vector6<f64>) -> Matrix6<f64> {
    let cross = a.cross_matrix();
    let mut hessian = Matrix6::identity();
    hessian
        .fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * a.norm_squared() - a * a.transpose()));
    hessian.fixed_view_mut::<3, 3>(0, 3).copy_from(&cross);
    hessian.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-cross));
    hessian -= row * row.transpose();
    hessian /= length;
    let rotation_curvature =
        (unit * a.transpose() + a * unit.transpose()) * 0.5 - Matrix3::identity() * unit.dot(a);
    let mut block = hessian.fixed_view_mut::<3, 3>(0, 0);
    block += rotation_curvature;
    hessian
}

fn apply(pose: &Isometry3<f64>, step: &Vector6<f64>) -> Isometry3<f64> {
    let rotation =
        Rotation3::new(Vector3::new(step[0], step[1], step[2])) * pose.rotation.to_rotation_matrix();
    let translation = pose.translation.vector + Vector3::new(step[3], step[4], step[5]);
    Isometry3::from_parts(Translation3::from(translation), rotation.into())
}

/// Refines `initial` to the least-squares pose.
pub(crate) fn refine(layout: &Layout, distances_mm: &[f64; PAIRS], initial: Isometry3<f64>) -> Refined {
    const MAX_ITERATIONS: u32 = 30;
    // A step this small (mm, rad) no longer moves the pose measurably.
    const STEP_DONE: f64 = 1e-8;
    let mut pose = initial;
    let mut jacobian = Jacobian::zeros();
    let mut curvature = Matrix6::zeros();
    let mut r = residuals_and_curvature(
        layout,
        distances_mm,
        &pose,
        Some(&mut jacobian),
        Some(&mut curvature),
    );
    let mut cost = r.norm_squared();
    let mut damping = 1e-6;
    let mut iterations = 0;
    let mut converged = false;
    while iterations < MAX_ITERATIONS {
        iterations += 1;
        let normal = jacobian.transpose() * jacobian;
        let gradient = jacobian.transpose() * r;
        let damp = |mut hessian: Matrix6<f64>| {
            for d in 0..6 {
                hessian[(d, d)] += damping * normal[(d, d)].max(1e-9);
            }
            hessian.cholesky().map(|c| -c.solve(&gradient))
        };
        // Newton where the full Hessian is positive definite, Gauss-Newton where it is not.
        let Some(step) = damp(normal + curvature).or_else(|| damp(normal)) else {
            damping *= 10.0;
            continue;
        };
        if step.norm() < STEP_DONE {
            converged = true;
            break;
        }
        let candidate = apply(&pose, &step);
        let mut candidate_jacobian = Jacobian::zeros();
        let mut candidate_curvature = Matrix6::zeros();
        let candidate_r = residuals_and_curvature(
            layout,
            distances_mm,
            &candidate,
            Some(&mut candidate_jacobian),
            Some(&mut candidate_curvature),
        );
        let candidate_cost = candidate_r.norm_squared();
        if candidate_cost <= cost {
            let improvement = cost - candidate_cost;
            pose = candidate;
            r = candidate_r;
            jacobian = candidate_jacobian;
            curvature = candidate_curvature;
            cost = candidate_cost;
            damping = (damping * 0.1).max(1e-12);
            if improvement <= 1e-12 * cost {
                converged = true;
                break;
            }
        } else {
            damping *= 10.0;
            // The cost only moves at round-off level, or no step lowers it any more: a minimum.
            if candidate_cost - cost <= 1e-12 * cost || damping > 1e8 {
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
