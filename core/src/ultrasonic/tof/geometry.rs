//! The TOF board's configuration: where the emitters and receivers sit, per-pair dead times, the
//! fixed mounting transforms (seed 003 eq. 1: T^EB, T^CR), and the distance noise. Loaded from JSON.

use nalgebra::{Isometry3, Matrix4, Point3, Vector3};
use serde::{Deserialize, Serialize};

/// Number of emitter -> receiver pairs; times and distances are in line order t11, t12, t13, t21, ...
pub const PAIRS: usize = 9;

/// Explicit transducer coordinates beyond this, mm, are refused: no board is 100 m across, and the
/// solver's squares of such numbers overflow.
pub(crate) const MAX_COORDINATE_MM: f64 = 1e5;

/// Board layout and calibration. Every field has the seed's value as default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TofGeometry {
    /// Side of the emitters' equilateral triangle, mm (used when `emitters_mm` is not given).
    pub emitter_side_mm: f64,
    /// Side of the receivers' equilateral triangle, mm (used when `receivers_mm` is not given).
    pub receiver_side_mm: f64,
    /// Explicit emitter positions in the emitter frame, mm: any non-collinear layout.
    pub emitters_mm: Option<[[f64; 3]; 3]>,
    /// Explicit receiver positions in the receiver frame, mm.
    pub receivers_mm: Option<[[f64; 3]; 3]>,
    /// Electronic delay of each pair, µs, subtracted from the raw times (line order).
    pub dead_times_us: [f64; PAIRS],
    /// One-sigma noise of one distance, mm (seed 003 Fig. 3a: 0.53 mm).
    pub distance_sigma_mm: f64,
    /// Ultrasound carrier, Hz (MA40S4S: 40 kHz); one period is the size of a threshold jump.
    pub carrier_hz: f64,
    /// T^EB: the emitter-side part's frame from the emitter board frame, 4x4 row-major, mm.
    pub part_e_from_emitter: Option<[f64; 16]>,
    /// T^CR: the receiver board frame from the receiver-side part's frame, 4x4 row-major, mm.
    pub receiver_from_part_r: Option<[f64; 16]>,
}

impl Default for TofGeometry {
    fn default() -> Self {
        Self {
            emitter_side_mm: 48.0,
            receiver_side_mm: 48.0,
            emitters_mm: None,
            receivers_mm: None,
            dead_times_us: [0.0; PAIRS],
            distance_sigma_mm: 0.53,
            carrier_hz: 40_000.0,
            part_e_from_emitter: None,
            receiver_from_part_r: None,
        }
    }
}

/// Why a geometry file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum GeometryError {
    #[error("geometry file: {0}")]
    Json(#[from] serde_json::Error),
    #[error("geometry: {0}")]
    Invalid(String),
}

/// The layout as points and transforms, checked.
#[derive(Debug, Clone)]
pub struct Layout {
    pub emitters: [Point3<f64>; 3],
    pub receivers: [Point3<f64>; 3],
    pub dead_times_us: [f64; PAIRS],
    pub distance_sigma_mm: f64,
    pub carrier_hz: f64,
    pub part_e_from_emitter: Isometry3<f64>,
    pub receiver_from_part_r: Isometry3<f64>,
}

/// Vertices of an equilateral triangle of side `side_mm` in z = 0, centred on the origin, at 90°,
/// 210°, 330° from +x (vertex 1 on +y).
pub(crate) fn equilateral_triangle_mm(side_mm: f64) -> [Point3<f64>; 3] {
    let radius = side_mm / 3f64.sqrt();
    [90f64, 210.0, 330.0].map(|deg| {
        let (sin, cos) = deg.to_radians().sin_cos();
        Point3::new(radius * cos, radius * sin, 0.0)
    })
}

impl TofGeometry {
    pub fn from_json(text: &str) -> Result<Self, GeometryError> {
        Ok(serde_json::from_str(text)?)
    }

    /// Checks the numbers and builds the points and transforms.
    pub fn layout(&self) -> Result<Layout, GeometryError> {
        let invalid = |what: String| Err(GeometryError::Invalid(what));
        let points = |explicit: Option<[[f64; 3]; 3]>, side_mm: f64, name: &str| match explicit {
            Some(points) if points.iter().flatten().all(|c| c.abs() <= MAX_COORDINATE_MM) => {
                Ok(points.map(|[x, y, z]| Point3::new(x, y, z)))
            }
            Some(_) => Err(GeometryError::Invalid(format!(
                "{name} coordinates must be finite numbers of mm within ±{MAX_COORDINATE_MM}"
            ))),
            None if side_mm.is_finite() && side_mm > 0.0 => Ok(equilateral_triangle_mm(side_mm)),
            None => Err(GeometryError::Invalid(format!(
                "{name} side must be a positive number of mm"
            ))),
        };
        let emitters = points(self.emitters_mm, self.emitter_side_mm, "emitter")?;
        let receivers = points(self.receivers_mm, self.receiver_side_mm, "receiver")?;
        for (name, triangle) in [("emitters", &emitters), ("receivers", &receivers)] {
            let normal = (triangle[1] - triangle[0]).cross(&(triangle[2] - triangle[0]));
            // Also catches NaN coordinates (the norm is then NaN and not above 1).
            if normal.norm().partial_cmp(&1.0) != Some(std::cmp::Ordering::Greater) {
                return invalid(format!("the three {name} are (nearly) collinear or not finite"));
            }
        }
        if self.dead_times_us.iter().any(|t| !t.is_finite()) {
            return invalid("dead times must be finite".into());
        }
        if !(self.distance_sigma_mm.is_finite() && self.distance_sigma_mm > 0.0) {
            return invalid("distance_sigma_mm must be positive".into());
        }
        if !(self.carrier_hz.is_finite() && self.carrier_hz > 0.0) {
            return invalid("carrier_hz must be positive".into());
        }
        Ok(Layout {
            emitters,
            receivers,
            dead_times_us: self.dead_times_us,
            distance_sigma_mm: self.distance_sigma_mm,
            carrier_hz: self.carrier_hz,
            part_e_from_emitter: rigid(self.part_e_from_emitter, "part_e_from_emitter")?,
            receiver_from_part_r: rigid(self.receiver_from_part_r, "receiver_from_part_r")?,
        })
    }
}

/// A 4x4 row-major rigid transform, checked to be a rotation plus translation.
fn rigid(matrix: Option<[f64; 16]>, name: &str) -> Result<Isometry3<f64>, GeometryError> {
    let Some(values) = matrix else {
        return Ok(Isometry3::identity());
    };
    let m = Matrix4::from_row_slice(&values);
    let rotation = m.fixed_view::<3, 3>(0, 0).into_owned();
    let orthonormal = (rotation.transpose() * rotation - nalgebra::Matrix3::identity()).norm() < 1e-6;
    let bottom_row_ok =
        (m.fixed_view::<1, 4>(3, 0) - nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0)).norm() < 1e-9;
    if !(orthonormal && bottom_row_ok && rotation.determinant() > 0.0) {
        return Err(GeometryError::Invalid(format!(
            "{name} is not a rigid transform (rotation + translation)"
        )));
    }
    let rotation = nalgebra::Rotation3::from_matrix_unchecked(rotation);
    let translation = Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]);
    Ok(Isometry3::from_parts(translation.into(), rotation.into()))
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn equilateral_layout_matches_the_convention() {
        let [e1, e2, e3] = equilateral_triangle_mm(48.0);
        assert!(e1.x.abs() < 1e-12 && (e1.y - 27.7128).abs() < 1e-4);
        assert!(((e2 - e1).norm() - 48.0).abs() < 1e-9 && ((e3 - e2).norm() - 48.0).abs() < 1e-9);
        assert!(e2.x < 0.0 && e3.x > 0.0);
    }

    #[test]
    fn bad_files_give_clear_errors() {
        assert!(
            TofGeometry::from_json(r#"{"emitter_sid_mm": 40}"#)
                .unwrap_err()
                .to_string()
                .contains("unknown field")
        );
        let collinear = TofGeometry {
            emitters_mm: Some([[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]),
            ..Default::default()
        };
        assert!(collinear.layout().unwrap_err().to_string().contains("collinear"));
        let skew = TofGeometry {
            part_e_from_emitter: Some([2.0, 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.]),
            ..Default::default()
        };
        assert!(skew.layout().unwrap_err().to_string().contains("rigid"));
        let infinite = TofGeometry {
            receivers_mm: Some([[0.0; 3], [0.0, f64::INFINITY, 0.0], [0.0, 0.0, 3856.0]]),
            ..Default::default()
        };
        assert!(infinite.layout().unwrap_err().to_string().contains("finite"));
        assert!(TofGeometry::default().layout().is_ok());
    }
}
