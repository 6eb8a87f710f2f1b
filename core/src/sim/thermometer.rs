//! The simulated thermometer beside each board: it reads the air off by a calibration bias and follows
//! it with a first-order lag (a sensor's thermal mass), and reports to 0.1 °C, as a DS18B20 would.
//!
//! Lag: dT_sensed/dt = (T_air - T_sensed)/τ, integrated exactly over each interval between readings
//! for an air temperature held over it (so a step in the air is followed as T_air + (T_0 - T_air)·e^(-t/τ)
//! at every reading); τ = 0 follows the air at once. The sensor starts settled at the air's temperature.

/// One thermometer's state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Thermometer {
    /// What the sensing element is at, and when it was last read (ns).
    sensed: Option<(f64, u64)>,
}

impl Thermometer {
    /// The temperature the thermometer reports at `at_ns` with the air at `air_c` (before the
    /// reporting resolution): the lagged air plus `bias_c`. Readings come in time order; a reading
    /// earlier than the last one is taken as simultaneous with it.
    pub(crate) fn read_c(&mut self, air_c: f64, at_ns: u64, bias_c: f64, time_constant_s: f64) -> f64 {
        let sensed_c = match self.sensed {
            Some((previous_c, last_ns)) if time_constant_s > 0.0 => {
                let dt_s = at_ns.saturating_sub(last_ns) as f64 * 1e-9;
                air_c + (previous_c - air_c) * (-dt_s / time_constant_s).exp()
            }
            _ => air_c,
        };
        self.sensed = Some((sensed_c, at_ns));
        sensed_c + bias_c
    }
}

/// The reported temperature: the thermometer's 0.1 °C resolution.
pub(crate) fn reported_c(temp_c: f64) -> f64 {
    (temp_c * 10.0).round() / 10.0
}
