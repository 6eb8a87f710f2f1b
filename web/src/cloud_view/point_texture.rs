//! WebGPU's copy of the cloud's points: a texture the vertex shader reads (`shader.wgsl`'s `vs_main`): one
//! `Rgba32Uint` texel per point, x, y, z as f32 bits and the colour as RGBA8, row after row; and the index
//! buffer that makes each point's quad four vertices (4p + corner) of two triangles, in one plain indexed
//! draw. No instancing: software GPUs (SwiftShader, in CI and on machines without a GPU) run an instanced
//! draw as one draw per instance, which cost ~19 µs per point (`scripts/bench_cloud_view.sh`,
//! BENCHMARKS.md). WebGL2 draws point sprites from a vertex buffer instead (`renderer.rs`).

use wgpu::util::DeviceExt;

/// Texels per row (WebGL2 guarantees 2048 in each dimension): up to 2048 x 2048 = 4 194 304 points.
const ROW_TEXELS: u32 = 2048;
/// Bytes per point (texel).
pub const POINT_BYTES: usize = 16;
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

/// How the shader's binding sees the texture.
pub const BINDING_TYPE: wgpu::BindingType = wgpu::BindingType::Texture {
    sample_type: wgpu::TextureSampleType::Uint,
    view_dimension: wgpu::TextureViewDimension::D2,
    multisampled: false,
};

/// Indices per point: two triangles over its four corners.
pub const INDICES_PER_POINT: u32 = 6;

pub struct PointTexture {
    texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    /// `INDICES_PER_POINT` u32 indices per texel: 4p, 4p+1, 4p+3, 4p, 4p+3, 4p+2.
    pub indices: wgpu::Buffer,
    /// Points written (the first `count` texels).
    pub count: u32,
}

/// Texels per row on `device`.
fn row_texels(device: &wgpu::Device) -> u32 {
    ROW_TEXELS.min(device.limits().max_texture_dimension_2d)
}

/// Rows of `width` texels that `points` points need.
fn rows(points: usize, width: u32) -> u32 {
    u32::try_from(points.div_ceil(width.max(1) as usize)).unwrap_or(u32::MAX)
}

/// The most points a texture can hold on `device`.
pub fn capacity(device: &wgpu::Device) -> usize {
    row_texels(device) as usize * device.limits().max_texture_dimension_2d as usize
}

/// Every how-many-th of `points` points is drawn on `device` (1: all; more: the cloud is larger than the
/// texture can hold, and the view shows an even sample of it).
pub fn sampling(device: &wgpu::Device, points: usize) -> usize {
    points.div_ceil(capacity(device).max(1)).max(1)
}

impl PointTexture {
    /// An empty texture of at least `rows` rows.
    pub fn new(device: &wgpu::Device, rows: u32) -> Self {
        let width = row_texels(device);
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("cloud points"),
            size: wgpu::Extent3d {
                width,
                height: rows.max(1),
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let points = width * rows.max(1);
        let indices: Vec<u32> = (0..points)
            .flat_map(|p| [0, 1, 3, 0, 3, 2].map(|corner| 4 * p + corner))
            .collect();
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cloud point quads"),
            contents: bytemuck::cast_slice(&indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        Self {
            texture,
            view,
            indices,
            count: 0,
        }
    }

    fn width(&self) -> u32 {
        self.texture.width()
    }

    /// Whether `points` points fit without a bigger texture.
    pub fn fits(&self, points: usize) -> bool {
        rows(points, self.width()) <= self.texture.height()
    }

    /// The rows a texture for `points` points should have: a power of two, so a growing cloud
    /// reallocates rarely, within the device's limit.
    pub fn rows_to_allocate(device: &wgpu::Device, points: usize) -> u32 {
        rows(points, row_texels(device))
            .max(1)
            .checked_next_power_of_two()
            .unwrap_or(u32::MAX)
            .min(device.limits().max_texture_dimension_2d)
    }

    /// Writes `packed` (`POINT_BYTES` per point, at most what fits) from the first texel on; `packed` is
    /// padded to whole rows here.
    pub fn write(&mut self, queue: &wgpu::Queue, packed: &mut Vec<u8>) {
        let points = (packed.len() / POINT_BYTES).min(self.width() as usize * self.texture.height() as usize);
        self.count = u32::try_from(points).unwrap_or(u32::MAX);
        if points == 0 {
            return;
        }
        let rows = rows(points, self.width());
        let row_bytes = self.width() as usize * POINT_BYTES;
        packed.resize(rows as usize * row_bytes, 0);
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &self.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            packed,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row_bytes as u32),
                rows_per_image: Some(rows),
            },
            wgpu::Extent3d {
                width: self.width(),
                height: rows,
                depth_or_array_layers: 1,
            },
        );
    }
}
