//! Speed of sound in air as a function of temperature, the seeds' fixed constant beside it, and which
//! reported temperatures a working thermometer can mean.

use std::ops::Range;

/// Temperature used when a sample carries none (or one no working thermometer means), °C.
pub(crate) const DEFAULT_TEMP_C: f64 = 20.0;

/// Air temperatures a reading is believed in, °C. The line grammar accepts -60..100 °C, but the air
/// around a cell is never below -40 °C (the rated floor of the usual thermometers: DS18B20, DHT22,
/// TMP36) and never at 85 °C or above. 85.0 exactly is also what a DS18B20-class part reports when
/// it was read before its first conversion (its power-on value), the commonest thermometer fault on
/// these boards. At 85 °C the speed of sound is 10.5 % above 20 °C's: every distance would read
/// 10.5 % long, silently.
pub(crate) const PLAUSIBLE_AIR_TEMP_C: Range<f64> = -40.0..85.0;

/// The temperature a reading reports, if a working thermometer can mean it (`None` otherwise: the
/// sample's temperature is unknown and [`DEFAULT_TEMP_C`] is assumed).
pub(crate) fn measured_air_temp_c(reported_c: Option<f64>) -> Option<f64> {
    reported_c.filter(|temp_c| PLAUSIBLE_AIR_TEMP_C.contains(temp_c))
}

/// The temperature the maths uses for a reading: the measured one, else [`DEFAULT_TEMP_C`].
pub(crate) fn air_temp_c(reported_c: Option<f64>) -> f64 {
    measured_air_temp_c(reported_c).unwrap_or(DEFAULT_TEMP_C)
}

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
pub(crate) fn speed_of_sound_slope_m_s_per_c(temp_c: f64) -> f64 {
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
    fn only_temperatures_a_working_thermometer_means_are_used() {
        for believed in [-40.0, -3.5, 21.4, 84.9] {
            assert_eq!(measured_air_temp_c(Some(believed)), Some(believed));
            assert_eq!(air_temp_c(Some(believed)), believed);
        }
        // The serial grammar accepts all of these; none is the air's temperature.
        for implausible in [-60.0, -40.1, 85.0, 99.9, 100.0, f64::NAN, f64::INFINITY] {
            assert_eq!(measured_air_temp_c(Some(implausible)), None, "{implausible}");
            assert_eq!(air_temp_c(Some(implausible)), DEFAULT_TEMP_C);
        }
        assert_eq!(air_temp_c(None), DEFAULT_TEMP_C);
        // What the DS18B20's power-on 85.0 °C would have done to every distance.
        let long_by = speed_of_sound_m_s(85.0) / speed_of_sound_m_s(DEFAULT_TEMP_C) - 1.0;
        assert!((long_by - 0.105).abs() < 5e-4, "{long_by}");
    }

    #[test]
    fn slope_matches_finite_difference() {
        for temp_c in [-20.0, 0.0, 20.0, 45.0] {
            let numeric = (speed_of_sound_m_s(temp_c + 1e-4) - speed_of_sound_m_s(temp_c - 1e-4)) / 2e-4;
            assert!((speed_of_sound_slope_m_s_per_c(temp_c) - numeric).abs() < 1e-7);
        }
    }
}
