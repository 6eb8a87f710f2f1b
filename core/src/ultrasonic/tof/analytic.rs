//! Seed 003's closed-form solution, generalised to any non-collinear layout:
//! step 1 trilaterates each receiver from its three distances and keeps the solution in front of the
//! emitters (z > 0); steps 2-3 build the receiver frame from the three receiver points and compose
//! `emitter_from_receiver`.
//!
//! The seed works in the frame F_B whose axes are the unit vectors B->E_i (eq. 2) and requires
//! |C R_j| = 1 in the same units (eq. 5), which only holds when both triangles have the same side
//! (b_E = b_R, as on its board). Building the frames from the points directly has no such restriction
//! and gives the same pose on exact data.

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, Vector3};

use super::geometry::{Layout, PAIRS};

/// Why the closed form has no answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum AnalyticError {
    #[error("receiver {receiver}: its three distances do not meet in a point (no sphere intersection)")]
    NoIntersection { receiver: usize },
    #[error("the three solved receivers are (nearly) collinear")]
    Degenerate,
}

impl AnalyticError {
    /// Its stable code on the wire (`problem_code`).
    pub(crate) fn code(&self) -> &'static str {
        match self {
            AnalyticError::NoIntersection { .. } => "no_sphere_intersection",
            AnalyticError::Degenerate => "degenerate",
        }
    }
}

/// Spheres around the three emitters with radii `radii_mm` meet in two points mirrored in the emitters'
/// plane; returns the one on the side of +z (in front), and how far the spheres miss meeting (mm², 0
/// when they meet).
fn trilaterate(emitters: &[Point3<f64>; 3], radii_mm: [f64; 3]) -> Option<(Point3<f64>, f64)> {
    let [p1, p2, p3] = emitters;
    let ex = (p2 - p1).try_normalize(1e-12)?;
    let i = ex.dot(&(p3 - p1));
    let ey = (p3 - p1 - ex * i).try_normalize(1e-12)?;
    let mut ez = ex.cross(&ey);
    // Keep "in front" meaning +z of the emitter frame whatever the emitter order.
    if ez.z < 0.0 {
        ez = -ez;
    }
    let d = (p2 - p1).norm();
    let j = ey.dot(&(p3 - p1));
    let [r1, r2, r3] = radii_mm;
    let x = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d);
    let y = (r1 * r1 - r3 * r3 + i * i + j * j) / (2.0 * j) - i * x / j;
    let z_squared = r1 * r1 - x * x - y * y;
    let miss = (-z_squared).max(0.0);
    let point = p1 + ex * x + ey * y + ez * z_squared.max(0.0).sqrt();
    Some((point, miss))
}

/// An orthonormal frame (as a rotation) from three points: x along p1->p2, z along the triangle normal.
fn triangle_frame(points: &[Point3<f64>; 3]) -> Option<Rotation3<f64>> {
    let x = (points[1] - points[0]).try_normalize(1e-9)?;
    let z = x.cross(&(points[2] - points[0])).try_normalize(1e-9)?;
    let y = z.cross(&x);
    Some(Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
        x, y, z,
    ])))
}

fn centroid(points: &[Point3<f64>; 3]) -> Point3<f64> {
    Point3::from((points[0].coords + points[1].coords + points[2].coords) / 3.0)
}

/// The receivers' positions in the emitter frame from the nine distances (line order).
/// Spheres that miss each other by up to `tolerance_mm2` (noise) are taken as touching.
pub(crate) fn receivers_in_emitter_frame(
    layout: &Layout,
    distances_mm: &[f64; PAIRS],
    tolerance_mm2: f64,
) -> Result<[Point3<f64>; 3], AnalyticError> {
    let mut points = [Point3::origin(); 3];
    for (receiver, point) in points.iter_mut().enumerate() {
        let radii = [0, 1, 2].map(|emitter| distances_mm[emitter * 3 + receiver]);
        let (solved, miss) = trilaterate(&layout.emitters, radii).ok_or(AnalyticError::Degenerate)?;
        if miss > tolerance_mm2 || !solved.coords.iter().all(|c| c.is_finite()) {
            return Err(AnalyticError::NoIntersection {
                receiver: receiver + 1,
            });
        }
        *point = solved;
    }
    Ok(points)
}

/// `emitter_from_receiver` by the closed form (no refinement).
pub fn solve(
    layout: &Layout,
    distances_mm: &[f64; PAIRS],
    tolerance_mm2: f64,
) -> Result<Isometry3<f64>, AnalyticError> {
    let in_emitter = receivers_in_emitter_frame(layout, distances_mm, tolerance_mm2)?;
    let emitter_from_triangle = triangle_frame(&in_emitter).ok_or(AnalyticError::Degenerate)?;
    let receiver_from_triangle = triangle_frame(&layout.receivers).ok_or(AnalyticError::Degenerate)?;
    let rotation = emitter_from_triangle * receiver_from_triangle.inverse();
    let translation: Vector3<f64> =
        centroid(&in_emitter).coords - rotation * centroid(&layout.receivers).coords;
    Ok(Isometry3::from_parts(
        Translation3::from(translation),
        rotation.into(),
    ))
}
