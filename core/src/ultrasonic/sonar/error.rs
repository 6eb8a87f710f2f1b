//! ΔD: first-order propagation of the input errors through D(d1, d2, L) (seed 000 eq. 4, analytic
//! Jacobian), with each source's share kept so the app can show what dominates.

use serde::{Deserialize, Serialize};

use super::{Located, Mode, SonarGeometry};
use crate::ultrasonic::sound::{speed_of_sound_m_s, speed_of_sound_slope_m_s_per_c};

/// One-sigma errors of the inputs (defaults, docs/ultrasonic.md: the HC-SR04's 3 mm resolution, ±1 µs
/// timing, ±1 mm baseline, ±1.5° axis angle, ±1 °C temperature). `resolution_m` is each sensor's
/// echo-time error, as the range it stands for in monostatic use (v·δt/2); `timing_us` the time
/// stamping of each echo.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ErrorBudget {
    pub resolution_m: f64,
    pub timing_us: f64,
    pub baseline_m: f64,
    pub axis_angle_deg: f64,
    pub temp_c: f64,
}

impl Default for ErrorBudget {
    fn default() -> Self {
        Self {
            resolution_m: 0.003,
            timing_us: 1.0,
            baseline_m: 0.001,
            axis_angle_deg: 1.5,
            temp_c: 1.0,
        }
    }
}

/// Why an error budget file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum BudgetError {
    #[error("error budget file: {0}")]
    Json(#[from] serde_json::Error),
    #[error("error budget: {0} must be a finite number >= 0")]
    Invalid(&'static str),
}

impl ErrorBudget {
    /// A budget from JSON (`{"timing_us": 2}`); fields not given keep their defaults.
    pub fn from_json(text: &str) -> Result<Self, BudgetError> {
        let budget: Self = serde_json::from_str(text)?;
        let fields = [
            ("resolution_m", budget.resolution_m),
            ("timing_us", budget.timing_us),
            ("baseline_m", budget.baseline_m),
            ("axis_angle_deg", budget.axis_angle_deg),
            ("temp_c", budget.temp_c),
        ];
        match fields
            .iter()
            .find(|(_, value)| !(value.is_finite() && *value >= 0.0))
        {
            Some((name, _)) => Err(BudgetError::Invalid(name)),
            None => Ok(budget),
        }
    }
}

/// ΔD and the share of each source (each the |∂D/∂q|·Δq term; `total_m` is their root sum square).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DistanceError {
    pub total_m: f64,
    pub resolution_m: f64,
    pub timing_m: f64,
    pub baseline_m: f64,
    /// Always 0: D is where the two range circles meet, which does not depend on where the sensors
    /// point (the axis angle only decides whether the object is in the beams). The seed's eq. 3 puts
    /// the angle into D and so gets a non-zero term; see `seed_000`.
    pub axis_m: f64,
    pub temperature_m: f64,
}

impl DistanceError {
    fn from_terms(resolution_m: f64, timing_m: f64, baseline_m: f64, temperature_m: f64) -> Self {
        let total_m =
            (resolution_m.powi(2) + timing_m.powi(2) + baseline_m.powi(2) + temperature_m.powi(2)).sqrt();
        Self {
            total_m,
            resolution_m,
            timing_m,
            baseline_m,
            axis_m: 0.0,
            temperature_m,
        }
    }
}

/// Errors of a sample measured as two distances (no times, no temperature involved): each
/// distance with its own resolution error.
pub(super) fn from_distances(budget: &ErrorBudget, located: &Located) -> DistanceError {
    let (dd1, dd2, dl) = located.partials;
    DistanceError::from_terms(
        dd1.hypot(dd2) * budget.resolution_m,
        0.0,
        dl.abs() * budget.baseline_m,
        0.0,
    )
}

/// Errors of a sample measured as two echo times at `temp_c`.
///
/// Every time error goes through d(t1, t2, v) of the wiring: monostatic d1 = v·t1/2, d2 = v·t2/2;
/// bistatic d1 = v·t1/2, d2 = v·t2 - d1, so an error of sensor 1's echo moves d2 the other way
/// (d2 inherits -δd1) and the two are correlated. The resolution is each sensor's echo-time error,
/// quoted as the range it stands for in monostatic use (3 mm = v·17.5 µs/2): in bistatic mode it
/// times sensor 2's whole path, δ(v·t2) = 2·resolution.
pub(super) fn from_times(
    geometry: &SonarGeometry,
    budget: &ErrorBudget,
    located: &Located,
    t1_us: f64,
    t2_us: f64,
    temp_c: f64,
) -> DistanceError {
    let (dd1, dd2, dl) = located.partials;
    let speed_m_s = speed_of_sound_m_s(temp_c);
    let (t1_s, t2_s) = (t1_us * 1e-6, t2_us * 1e-6);
    // Jacobian of (d1, d2) with respect to (t1, t2, v).
    let (d1_t1, d1_t2, d1_v) = (speed_m_s / 2.0, 0.0, t1_s / 2.0);
    let (d2_t1, d2_t2, d2_v) = match geometry.mode {
        Mode::Monostatic => (0.0, speed_m_s / 2.0, t2_s / 2.0),
        Mode::Bistatic => (-speed_m_s / 2.0, speed_m_s, t2_s - t1_s / 2.0),
    };
    // D along each echo time and along v: the correlated terms add before they are squared.
    let along_t1 = dd1 * d1_t1 + dd2 * d2_t1;
    let along_t2 = dd1 * d1_t2 + dd2 * d2_t2;
    let along_v = dd1 * d1_v + dd2 * d2_v;
    let by_times = |time_error_s: f64| along_t1.hypot(along_t2) * time_error_s;
    let resolution_s = 2.0 * budget.resolution_m / speed_m_s;
    DistanceError::from_terms(
        by_times(resolution_s),
        by_times(budget.timing_us * 1e-6),
        dl.abs() * budget.baseline_m,
        (along_v * speed_of_sound_slope_m_s_per_c(temp_c)).abs() * budget.temp_c,
    )
}
