//! A camera at another illumination level, for seed 004's lighting experiment (its Table 2) without a lux
//! meter: the photo's sRGB pixels are taken back to linear light, scaled by the illumination ratio, turned
//! into electrons on a small webcam sensor with shot noise (Poisson, as Gaussian) and read noise, clipped at
//! the full well, amplified by the camera's automatic gain, and encoded back to sRGB. In dim light the gain
//! brings the brightness back but amplifies the noise (up to `max_gain`, then the image also darkens); in
//! strong light the exposure is not shortened (a webcam's auto-exposure lags and glare exceeds its range),
//! so highlights clip to white.

use crate::rng::Rng;

/// The sensor behind the simulated exposure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensor {
    /// Electrons at which a pixel saturates (small webcam pixels: a few thousand).
    pub full_well_e: f64,
    /// Read noise, electrons RMS.
    pub read_noise_e: f64,
    /// Largest automatic gain used to make up for dim light.
    pub max_gain: f64,
}

impl Default for Sensor {
    fn default() -> Self {
        Self {
            full_well_e: 6000.0,
            read_noise_e: 6.0,
            max_gain: 8.0,
        }
    }
}

fn to_linear(v: u8) -> f64 {
    let c = f64::from(v) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn to_srgb(linear: f64) -> u8 {
    let l = linear.clamp(0.0, 1.0);
    let c = if l <= 0.003_130_8 {
        12.92 * l
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    };
    (c * 255.0).round() as u8
}

/// `pixels` (8-bit sRGB, any channel layout) as seen at `ratio` times the light it was taken in. The
/// photo's own light is taken to fill the sensor to its pixel values (ratio 1 adds only the noise).
pub fn expose(pixels: &[u8], ratio: f64, sensor: &Sensor, rng: &mut Rng, out: &mut Vec<u8>) {
    let table: Vec<f64> = (0..=255).map(to_linear).collect();
    let ratio = ratio.max(0.0);
    let gain = if ratio > 0.0 {
        (1.0 / ratio).clamp(1.0, sensor.max_gain)
    } else {
        sensor.max_gain
    };
    out.clear();
    out.extend(pixels.iter().map(|&v| {
        let electrons = table[usize::from(v)] * ratio * sensor.full_well_e;
        let noise = (electrons + sensor.read_noise_e.powi(2)).sqrt() * rng.normal();
        let collected = (electrons + noise).min(sensor.full_well_e);
        to_srgb(gain * collected / sensor.full_well_e)
    }));
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn dim_light_is_noisier_and_strong_light_clips() {
        let pixels: Vec<u8> = (0..=255).collect();
        let mut rng = Rng::new(1);
        let (mut dim, mut bright, mut same) = (Vec::new(), Vec::new(), Vec::new());
        expose(&pixels, 0.2, &Sensor::default(), &mut rng, &mut dim);
        expose(&pixels, 3.0, &Sensor::default(), &mut rng, &mut bright);
        expose(&pixels, 1.0, &Sensor::default(), &mut rng, &mut same);
        let rms = |v: &[u8]| {
            let sum: f64 = v
                .iter()
                .zip(&pixels)
                .map(|(a, b)| (f64::from(*a) - f64::from(*b)).powi(2))
                .sum();
            (sum / v.len() as f64).sqrt()
        };
        assert!(
            rms(&dim) > 2.0 * rms(&same),
            "gain amplifies the noise: {} vs {}",
            rms(&dim),
            rms(&same)
        );
        let clipped = bright.iter().filter(|&&v| v == 255).count();
        assert!(clipped > 90, "{clipped} of 256 clipped at 3x");
        let off = same
            .iter()
            .zip(&pixels)
            .map(|(a, b)| (i32::from(*a) - i32::from(*b)).abs())
            .max();
        assert!(off.unwrap() <= 12, "ratio 1 only adds noise: {off:?}");
    }
}
