//! Speed of sound in air as a function of temperature, and the seeds' fixed constant beside it.

/// Temperature used when a sample carries none, °C.
pub const DEFAULT_TEMP_C: f64 = 20.0;

/// Seed 000's fixed speed of sound (its `speedOfSound = 343.0`), m/s, for comparison only.
pub const SEED_000_SPEED_M_S: f64 = 343.0;

/// Speed of sound in dry air at `temp_c` °C: `v(T) = 331.3·sqrt(1 + T/273.15)` m/s.
///
/// At 20 °C this is 343.21 m/s, so the seed's 343 m/s is right only near 20 °C; at 30 °C the fixed
/// constant under-reads distances by 1.7 % (5 °C is ~0.9 %, as seed 003 notes).
pub fn speed_of_sound_m_s(temp_c: f64) -> f64 {
    331.3 * (1.0 + temp_c / 273.15).sqrt()
}

/// d v / d T at `temp_c`, (m/s)/°C: used to propagate a temperature error.
pub fn speed_of_sound_slope_m_s_per_c(temp_c: f64) -> f64 {
    speed_of_sound_m_s(temp_c) / (2.0 * (273.15 + temp_c))
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn hand_checked_values() {
        assert!((speed_of_sound_m_s(0.0) - 331.3).abs() < 1e-12);
        // 331.3 * sqrt(293.15 / 273.15) = 343.2146...
        assert!((speed_of_sound_m_s(20.0) - 343.2146).abs() < 1e-3);
        assert!((speed_of_sound_m_s(30.0) - 349.0197).abs() < 1e-3);
    }

    #[test]
    fn slope_matches_finite_difference() {
        for temp_c in [-20.0, 0.0, 20.0, 45.0] {
            let numeric = (speed_of_sound_m_s(temp_c + 1e-4) - speed_of_sound_m_s(temp_c - 1e-4)) / 2e-4;
            assert!((speed_of_sound_slope_m_s_per_c(temp_c) - numeric).abs() < 1e-7);
        }
    }
}
