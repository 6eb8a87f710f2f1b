//! The TOF board's measuring schedules (seed 003 Figs. 4 and 5), sample by sample: the receiver moved
//! along the emitters' axis through the linearity distances, and moved sideways at several distances
//! without re-orientation (Fig. 5a's protocol). Both repeat; a run takes one pass.

/// The receiver turned half a turn about x and about z: R1 faces E1, R3 faces E2, R2 faces E3, so those
/// three pairs lie on lines parallel to the axis and their distance is the receiver's z.
pub(crate) const COAXIAL_RPY_DEG: [f64; 3] = [180.0, 0.0, 180.0];

/// Seed 003 Fig. 4's range, 0-70 cm, finer where the near field bends it, to 690 mm (10 mm inside the
/// range); 750 mm is beyond it.
pub const LINEARITY_DISTANCES_MM: [f64; 26] = [
    2.0, 4.0, 6.0, 8.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 75.0, 100.0, 150.0, 200.0, 250.0, 300.0,
    350.0, 400.0, 450.0, 500.0, 550.0, 600.0, 650.0, 690.0, 750.0,
];
/// Samples at each linearity distance (the noise of their median: 1.25·0.53 mm/√200 = 0.047 mm).
pub(crate) const LINEARITY_SAMPLES_PER_STEP: u64 = 200;
/// One pass of the axial sweep, samples.
pub const AXIAL_SWEEP_SAMPLES: u64 = LINEARITY_DISTANCES_MM.len() as u64 * LINEARITY_SAMPLES_PER_STEP;

/// Seed 003 Fig. 5's initial (axial) distances, with its 41 cm (Fig. 9), to 10 mm inside the range.
pub const FOV_DISTANCES_MM: [f64; 15] = [
    20.0, 50.0, 100.0, 150.0, 200.0, 250.0, 300.0, 350.0, 410.0, 450.0, 500.0, 550.0, 600.0, 650.0, 690.0,
];
/// The sideways move's angle step (the angle of the receiver seen from the emitters), degrees.
pub const FOV_ANGLE_STEP_DEG: f64 = 0.5;
/// Angles per distance: 0° to 80°.
pub(crate) const FOV_ANGLES: u64 = 161;
/// One pass of the lateral sweep, samples (one per angle: what is heard does not depend on chance).
pub const LATERAL_SWEEP_SAMPLES: u64 = FOV_DISTANCES_MM.len() as u64 * FOV_ANGLES;

/// Seed 003 Fig. 8's pose of the foot's receiver below the pelvis's emitters, mm.
pub const FIG8_XYZ_MM: [f64; 3] = [140.0, 80.0, 410.0];

/// The axial sweep's distance at sample `n`, mm.
pub(crate) fn axial_sweep_mm(n: u64) -> f64 {
    let step = (n / LINEARITY_SAMPLES_PER_STEP) as usize % LINEARITY_DISTANCES_MM.len();
    LINEARITY_DISTANCES_MM[step]
}

/// The lateral sweep at sample `n`: (axial distance mm, angle off the axis degrees).
pub(crate) fn lateral_sweep(n: u64) -> (f64, f64) {
    let n = n % LATERAL_SWEEP_SAMPLES;
    let distance = FOV_DISTANCES_MM[(n / FOV_ANGLES) as usize];
    (distance, (n % FOV_ANGLES) as f64 * FOV_ANGLE_STEP_DEG)
}
