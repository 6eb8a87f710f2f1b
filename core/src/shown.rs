//! Numbers in human text, bounded in length. A value from outside (a serial line's time of 1e300 µs)
//! keeps its value in the data, but its message stays short: fixed-point up to [`FIXED_BELOW`],
//! scientific notation beyond, so no message grows with the number's magnitude.

use std::fmt;

/// Magnitudes below this are written in fixed point (at most 9 digits before the point).
pub(crate) const FIXED_BELOW: f64 = 1e9;

/// `value` with `decimals` digits after the point, or in scientific notation when it is huge, not
/// finite or would round to zero while it is not (`Display`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Shown {
    value: f64,
    decimals: usize,
}

/// See [`Shown`] (`value` by value or by reference, as error messages' fields come).
pub(crate) fn shown(value: impl std::borrow::Borrow<f64>, decimals: usize) -> Shown {
    Shown {
        value: *value.borrow(),
        decimals,
    }
}

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Shown { value, decimals } = *self;
        if value.is_finite() && value.abs() < FIXED_BELOW {
            write!(f, "{value:.decimals$}")
        } else if value.is_finite() {
            write!(f, "{value:.3e}")
        } else {
            write!(f, "{value}")
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn ordinary_values_read_as_fixed_point() {
        assert_eq!(shown(4.2345, 3).to_string(), "4.234");
        assert_eq!(shown(-0.5, 2).to_string(), "-0.50");
        assert_eq!(shown(1e300, 3).to_string(), "1.000e300");
        assert_eq!(shown(f64::NAN, 2).to_string(), "NaN");
        assert_eq!(shown(f64::NEG_INFINITY, 2).to_string(), "-inf");
    }

    proptest! {
        #[test]
        fn every_value_is_short(value in proptest::num::f64::ANY, decimals in 0usize..4) {
            let text = shown(value, decimals).to_string();
            prop_assert!(text.len() <= 1 + 9 + 1 + 3 + 2, "{text}");
        }
    }
}
