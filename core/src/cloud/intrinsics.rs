//! Camera intrinsics for depth images: the flat JSON `{"width","height","fx","fy","cx","cy",
//! "depth_scale","depth_trunc_m"}` (docs/cli.md), or a file with them in a `"depth"` object.

use serde::Deserialize;

/// Why a cloud cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CloudError {
    #[error("intrinsics are not valid: {0}")]
    Intrinsics(String),
    #[error("depth image is {got_width}x{got_height}, the intrinsics say {width}x{height}")]
    Size {
        width: usize,
        height: usize,
        got_width: usize,
        got_height: usize,
    },
    #[error("{what} holds {got} values, a {width}x{height} image needs {expected}")]
    Length {
        what: &'static str,
        width: usize,
        height: usize,
        expected: usize,
        got: usize,
    },
    #[error("stride must be >= 1")]
    Stride,
    #[error("voxel size must be finite and > 0, got {0}")]
    Voxel(f32),
    #[error("depth image: {0}")]
    DepthPng(String),
}

/// Pinhole intrinsics of a depth camera, and how to read its depth values.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct Intrinsics {
    pub width: usize,
    pub height: usize,
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
    /// Depth units per metre (1000 for millimetres).
    #[serde(default = "default_scale")]
    pub depth_scale: f64,
    /// Depths at or beyond this many metres are dropped.
    #[serde(default = "default_trunc")]
    pub depth_trunc_m: f64,
}

fn default_scale() -> f64 {
    1000.0
}

fn default_trunc() -> f64 {
    10.0
}

impl Intrinsics {
    pub fn from_json(text: &str) -> Result<Self, CloudError> {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| CloudError::Intrinsics(e.to_string()))?;
        let inner = value.get("depth").filter(|d| d.is_object()).unwrap_or(&value);
        let intrinsics: Intrinsics =
            serde_json::from_value(inner.clone()).map_err(|e| CloudError::Intrinsics(e.to_string()))?;
        intrinsics.check()
    }

    fn check(self) -> Result<Self, CloudError> {
        let finite = [
            self.fx,
            self.fy,
            self.cx,
            self.cy,
            self.depth_scale,
            self.depth_trunc_m,
        ];
        if self.width == 0 || self.height == 0 || self.width > 16384 || self.height > 16384 {
            return Err(CloudError::Intrinsics(format!(
                "size {}x{} is not 1..=16384",
                self.width, self.height
            )));
        }
        if finite.iter().any(|v| !v.is_finite())
            || self.fx <= 0.0
            || self.fy <= 0.0
            || self.depth_scale <= 0.0
        {
            return Err(CloudError::Intrinsics(
                "fx, fy and depth_scale must be finite and > 0".into(),
            ));
        }
        Ok(self)
    }

    /// The seed's pseudo-depth camera: fx = fy = 500, cx = w // 2, cy = h // 2, depth already in metres.
    pub(crate) fn seed_004(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            fx: 500.0,
            fy: 500.0,
            cx: (width / 2) as f64,
            cy: (height / 2) as f64,
            depth_scale: 1.0,
            depth_trunc_m: f64::INFINITY,
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn flat_and_nested_intrinsics_parse_and_bad_ones_say_why() {
        let flat = Intrinsics::from_json(r#"{"width":640,"height":480,"fx":500,"fy":500,"cx":320,"cy":240}"#)
            .unwrap();
        assert_eq!((flat.depth_scale, flat.depth_trunc_m), (1000.0, 10.0));
        let nested = Intrinsics::from_json(
            r#"{"depth":{"width":640,"height":480,"fx":572.9,"fy":542.7,"cx":314.6,"cy":240.2},"color":{}}"#,
        )
        .unwrap();
        assert_eq!(nested.fx, 572.9);
        let bad = Intrinsics::from_json(r#"{"width":640,"height":480,"fx":0,"fy":1,"cx":1,"cy":1}"#);
        assert!(bad.unwrap_err().to_string().contains("fx"));
        assert!(
            Intrinsics::from_json("{}")
                .unwrap_err()
                .to_string()
                .contains("missing field")
        );
    }
}
