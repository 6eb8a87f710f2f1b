//! What the pair's echoes come from, and where it is given the two distances.
//!
//! - [`Target::Point`]: a small object (a pole, an arm, an edge). Both sensors hear it along their
//!   lines to it: it is on the circle of radius d1 around sensor 1 and of radius d2 around sensor 2.
//! - [`Target::Plane`]: a flat plate, a wall, a box side wider than the beams. A sensor hears it
//!   along its perpendicular (the specular echo), so a monostatic reading is the sensor's
//!   perpendicular distance to the plane, and sensor 2's bistatic path runs from sensor 1 to the
//!   plane and back to sensor 2 by the law of reflection.
//!
//! Plane, in the pair's frame (sensor 1 at (-L/2, 0), sensor 2 at (+L/2, 0)): n·p = h, unit normal
//! n = (sin α, cos α) pointing away from the pair, h the midpoint's distance to it. Then:
//!
//! - monostatic: d1 = h + (L/2)·sin α, d2 = h - (L/2)·sin α, so sin α = (d1 - d2)/L and
//!   h = (d1 + d2)/2;
//! - bistatic, with the path P = v·t2 = d1 + d2: sensor 2 hears sensor 1's image in the plane,
//!   s1' = s1 + 2·d1·n, so P² = |s2 - s1'|² = L² - 4·L·d1·sin α + 4·d1², which gives
//!   sin α = (L² + 4·d1² - P²)/(4·L·d1) and h = d1 - (L/2)·sin α = (4·d1² + P² - L²)/(8·d1).
//!
//! The plane's position is the point of it nearest the midpoint, h·n, and D = h. For a plate
//! perpendicular to the pair's bisector (α = 0) the monostatic readings are both the perpendicular
//! distance Y, and the point model reads D = sqrt(Y² - L²/4) instead of Y: 17.2 mm short at 0.3 m,
//! 10.1 mm at 0.5 m (L = 0.2 m; `plane_target_tests`).

use serde::{Deserialize, Serialize};

use super::{Mode, SonarProblem};

crate::named_enum! {
    /// What the echoes come from.
    #[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
    #[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
    pub enum Target("target") {
        /// A small object: both ranges end at the same point.
        #[default]
        Point = "point",
        /// A flat surface: each sensor hears its perpendicular (monostatic) or the mirror path.
        Plane = "plane",
    }
}

/// Where the target is, with the first-order sensitivities of D the error propagation needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Located {
    pub x_m: f64,
    pub y_m: f64,
    /// D: the point's distance from the midpoint, or the plane's.
    pub distance_m: f64,
    /// ∂D/∂d1, ∂D/∂d2, ∂D/∂L (d2 as the pair's second distance: in bistatic mode v·t2 - d1).
    pub partials: (f64, f64, f64),
    /// Direction of each sensor's echo from its sensor, rad from +y toward +x: the line to the
    /// point, or the plane's specular directions (bistatic: sensor 1's own perpendicular and the
    /// reflection point seen from each sensor, all three must be in the beams).
    pub echo_directions_rad: EchoDirections,
}

/// Directions each sensor must hear along, rad from +y toward +x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EchoDirections {
    pub sensor_1: [f64; 2],
    pub sensor_2: f64,
}

/// Distances below this from the baseline count as on it (the Jacobian blows up there).
const ON_BASELINE_M: f64 = 1e-6;

/// Locates `target` from the pair's distances (`d2_m` in bistatic mode the path less d1).
pub fn locate(
    target: Target,
    mode: Mode,
    baseline_m: f64,
    d1_m: f64,
    d2_m: f64,
) -> Result<Located, SonarProblem> {
    if !(baseline_m.is_finite() && baseline_m > 0.0) {
        return Err(SonarProblem::NotFinite);
    }
    match target {
        Target::Point => locate_point(baseline_m, d1_m, d2_m),
        Target::Plane => locate_plane(mode, baseline_m, d1_m, d2_m),
    }
}

/// Where the circles of radii d1, d2 around the sensors meet (y ≥ 0):
/// x = (d1² - d2²)/(2L), y = sqrt(d1² - (x + L/2)²), D² = (d1² + d2²)/2 - L²/4 (Apollonius).
fn locate_point(baseline_m: f64, d1_m: f64, d2_m: f64) -> Result<Located, SonarProblem> {
    let half = baseline_m / 2.0;
    let x_m = (d1_m * d1_m - d2_m * d2_m) / (2.0 * baseline_m);
    let y_squared = d1_m * d1_m - (x_m + half).powi(2);
    if y_squared < 0.0 {
        return Err(SonarProblem::NoIntersection);
    }
    let y_m = y_squared.sqrt();
    if y_m < ON_BASELINE_M {
        return Err(SonarProblem::OnBaseline);
    }
    let distance_m = x_m.hypot(y_m);
    let two_d = 2.0 * distance_m;
    let line_from = |sensor_x_m: f64| (x_m - sensor_x_m).atan2(y_m);
    Ok(Located {
        x_m,
        y_m,
        distance_m,
        partials: (d1_m / two_d, d2_m / two_d, -baseline_m / (2.0 * two_d)),
        echo_directions_rad: EchoDirections {
            sensor_1: [line_from(-half); 2],
            sensor_2: line_from(half),
        },
    })
}

/// The plane whose specular echoes give d1, d2 (module docs).
fn locate_plane(mode: Mode, baseline_m: f64, d1_m: f64, d2_m: f64) -> Result<Located, SonarProblem> {
    let l = baseline_m;
    let (sin_alpha, distance_m, partials) = match mode {
        Mode::Monostatic => ((d1_m - d2_m) / l, (d1_m + d2_m) / 2.0, (0.5, 0.5, 0.0)),
        Mode::Bistatic => {
            let path_m = d1_m + d2_m;
            let sin_alpha = (l * l + 4.0 * d1_m * d1_m - path_m * path_m) / (4.0 * l * d1_m);
            let distance_m = (4.0 * d1_m * d1_m + path_m * path_m - l * l) / (8.0 * d1_m);
            // ∂h/∂P = P/(4·d1); ∂h/∂d1 at fixed P = 1/2 - (P² - L²)/(8·d1²); d2 moves P one for one.
            let by_path = path_m / (4.0 * d1_m);
            let by_d1 = 0.5 - (path_m * path_m - l * l) / (8.0 * d1_m * d1_m) + by_path;
            (sin_alpha, distance_m, (by_d1, by_path, -l / (4.0 * d1_m)))
        }
    };
    // Also refuses NaN.
    if sin_alpha
        .abs()
        .partial_cmp(&1.0)
        .is_none_or(|order| order.is_gt())
    {
        return Err(SonarProblem::NoIntersection);
    }
    let alpha = sin_alpha.asin();
    let (x_m, y_m) = (distance_m * sin_alpha, distance_m * alpha.cos());
    if y_m.partial_cmp(&ON_BASELINE_M).is_none_or(|order| order.is_lt()) {
        return Err(SonarProblem::OnBaseline);
    }
    let echo_directions_rad = match mode {
        Mode::Monostatic => EchoDirections {
            sensor_1: [alpha; 2],
            sensor_2: alpha,
        },
        Mode::Bistatic => {
            // The reflection point lies on the line from sensor 1's image to sensor 2, where it
            // crosses the plane: a fraction d1/(d1 + d2⊥) of the way, d2⊥ = h - (L/2)·sin α.
            let half = l / 2.0;
            let perpendicular_2 = distance_m - half * sin_alpha;
            let image = (-half + 2.0 * d1_m * sin_alpha, 2.0 * d1_m * alpha.cos());
            let u = d1_m / (d1_m + perpendicular_2);
            let reflection = (image.0 + u * (half - image.0), image.1 * (1.0 - u));
            EchoDirections {
                sensor_1: [alpha, (reflection.0 + half).atan2(reflection.1)],
                sensor_2: (reflection.0 - half).atan2(reflection.1),
            }
        }
    };
    Ok(Located {
        x_m,
        y_m,
        distance_m,
        partials,
        echo_directions_rad,
    })
}
