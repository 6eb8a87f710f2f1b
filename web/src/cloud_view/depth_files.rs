//! Files dropped on the 3D view: a 16-bit depth PNG, its intrinsics JSON and optionally a colour image of
//! the same size, gathered in any order and turned into a cloud once the depth and intrinsics are both
//! there. Plain state (the browser decodes colour images and hands over RGBA), tested natively.

use cobotsense_core::cloud::{ColorFrameDyn, DepthPng, Intrinsics, PointCloud, from_depth};
use cobotsense_core::vision::{PackedFrame, PixelFormat};

/// What a dropped file is taken for, by its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    Intrinsics,
    /// A PNG: a depth image if it is 16-bit grayscale, else a colour image.
    Png,
    /// Another image format the browser decodes (colour).
    Image,
    Unknown,
}

pub fn kind_of(name: &str) -> FileKind {
    let lower = name.to_ascii_lowercase();
    match lower.rsplit('.').next() {
        Some("json") => FileKind::Intrinsics,
        Some("png") => FileKind::Png,
        Some("jpg" | "jpeg" | "webp" | "bmp") => FileKind::Image,
        _ => FileKind::Unknown,
    }
}

/// A colour image as RGBA bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct Rgba {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<u8>,
}

/// A dropped file's name and what was read from it.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedFile<T> {
    pub name: String,
    pub content: T,
}

impl<T> NamedFile<T> {
    fn new(name: &str, content: T) -> Self {
        Self {
            name: name.to_owned(),
            content,
        }
    }
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct DepthFiles {
    pub depth: Option<NamedFile<DepthPng>>,
    pub intrinsics: Option<NamedFile<Intrinsics>>,
    pub color: Option<NamedFile<Rgba>>,
}

impl DepthFiles {
    pub fn add_intrinsics(&mut self, name: &str, text: &str) -> Result<(), String> {
        let intrinsics = Intrinsics::from_json(text).map_err(|e| format!("{name}: {e}"))?;
        self.intrinsics = Some(NamedFile::new(name, intrinsics));
        Ok(())
    }

    /// Takes a PNG as the depth image when it is one; `false` when it is not (a colour image, then).
    pub fn add_png(&mut self, name: &str, bytes: &[u8]) -> bool {
        match DepthPng::decode(bytes) {
            Ok(depth) => {
                self.depth = Some(NamedFile::new(name, depth));
                true
            }
            Err(_) => false,
        }
    }

    pub fn add_color(&mut self, name: &str, color: Rgba) {
        self.color = Some(NamedFile::new(name, color));
    }

    /// What is still needed before a cloud can be built, for people.
    pub fn missing(&self) -> Option<&'static str> {
        match (&self.depth, &self.intrinsics) {
            (None, None) => {
                Some("drop a 16-bit depth PNG and its intrinsics JSON (and a colour image, optional)")
            }
            (None, Some(_)) => Some("now drop the 16-bit depth PNG"),
            (Some(_), None) => Some("now drop the intrinsics JSON"),
            (Some(_), Some(_)) => None,
        }
    }

    /// Builds the cloud into `cloud` and says what it built; `Ok(None)` while files are missing. A colour
    /// image of another size than the depth is left out (and said so).
    pub fn build(&self, stride: usize, cloud: &mut PointCloud) -> Result<Option<String>, String> {
        let (Some(depth_file), Some(intrinsics)) = (&self.depth, &self.intrinsics) else {
            return Ok(None);
        };
        let (depth_name, depth) = (&depth_file.name, &depth_file.content);
        // The colour image, when it is readable and of the depth's size.
        let color_frame = self.color.as_ref().and_then(|file| {
            let c = &file.content;
            let frame = PackedFrame::new(c.width, c.height, PixelFormat::Rgba, &c.pixels).ok()?;
            ((c.width, c.height) == (depth.width, depth.height)).then_some(frame)
        });
        from_depth(
            &depth.image(),
            &intrinsics.content,
            color_frame.as_ref().map(|f| f as &dyn ColorFrameDyn),
            stride,
            cloud,
        )
        .map_err(|e| format!("{depth_name}: {e}"))?;
        let colour = match (&color_frame, &self.color) {
            (Some(_), Some(file)) => format!(", colours from {}", file.name),
            (None, Some(NamedFile { name, content: c })) => format!(
                ", {name} left out: {}x{} is not the depth's {}x{}",
                c.width, c.height, depth.width, depth.height
            ),
            (_, None) => String::new(),
        };
        Ok(Some(format!("{} points from {depth_name}{colour}", cloud.len())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn depth_png(width: u32, height: u32, value: u16) -> Vec<u8> {
        let mut bytes = Vec::new();
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_color(png::ColorType::Grayscale);
        encoder.set_depth(png::BitDepth::Sixteen);
        let mut writer = encoder.write_header().unwrap();
        let data: Vec<u8> = (0..width * height).flat_map(|_| value.to_be_bytes()).collect();
        writer.write_image_data(&data).unwrap();
        writer.finish().unwrap();
        bytes
    }

    #[test]
    fn files_in_any_order_make_a_cloud() {
        assert_eq!(kind_of("Depth.PNG"), FileKind::Png);
        assert_eq!(kind_of("intrinsics.json"), FileKind::Intrinsics);
        assert_eq!(kind_of("color.jpg"), FileKind::Image);
        let mut files = DepthFiles::default();
        let mut cloud = PointCloud::default();
        assert_eq!(files.build(1, &mut cloud), Ok(None));
        assert!(files.add_png("depth.png", &depth_png(4, 3, 1500)));
        assert_eq!(files.missing(), Some("now drop the intrinsics JSON"));
        files
            .add_intrinsics(
                "k.json",
                r#"{"width":4,"height":3,"fx":2,"fy":2,"cx":2,"cy":1.5}"#,
            )
            .unwrap();
        files.add_color(
            "c.png",
            Rgba {
                width: 4,
                height: 3,
                pixels: vec![200; 48],
            },
        );
        let said = files.build(1, &mut cloud).unwrap().unwrap();
        assert_eq!(cloud.len(), 12);
        assert!(cloud.positions.iter().all(|p| (p[2] - 1.5).abs() < 1e-6));
        assert_eq!(cloud.colors[0], [200, 200, 200]);
        assert_eq!(said, "12 points from depth.png, colours from c.png");
        // A colour image of another size is left out, and said so.
        files.add_color(
            "small.png",
            Rgba {
                width: 2,
                height: 2,
                pixels: vec![0; 16],
            },
        );
        assert!(
            files
                .build(1, &mut cloud)
                .unwrap()
                .unwrap()
                .contains("small.png left out")
        );
        // Intrinsics for another size: a clear error.
        files
            .add_intrinsics(
                "k.json",
                r#"{"width":8,"height":3,"fx":2,"fy":2,"cx":2,"cy":1.5}"#,
            )
            .unwrap();
        assert!(files.build(1, &mut cloud).unwrap_err().contains("depth.png"));
        assert!(!files.add_png("photo.png", b"not a png"));
        assert!(
            files
                .add_intrinsics("bad.json", "{}")
                .unwrap_err()
                .starts_with("bad.json")
        );
    }
}
