//! The pieces the 3D view's pipelines share (`renderer.rs`, `point_raster.rs`, and the native bench): the
//! uniform block at binding 0 of every layout, storage buffers, entries of a bind group, the WGSL prelude,
//! the frame's render pass, render targets and reading one back.

/// The uniform block (`uniforms.wgsl`), binding 0, seen by `visibility`.
pub fn uniforms(visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    buffer(wgpu::BufferBindingType::Uniform, 0, visibility)
}

/// A storage buffer at `binding`, read-only or not.
pub fn storage(read_only: bool, binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    buffer(
        wgpu::BufferBindingType::Storage { read_only },
        binding,
        visibility,
    )
}

fn buffer(
    ty: wgpu::BufferBindingType,
    binding: u32,
    visibility: wgpu::ShaderStages,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A bind group's entry.
pub fn entry(binding: u32, resource: wgpu::BindingResource<'_>) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry { binding, resource }
}

/// A WGSL module of the view: the uniform block (`uniforms.wgsl`), then `source`.
pub fn module(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(format!("{}\n{source}", include_str!("uniforms.wgsl")).into()),
    })
}

/// The frame's render pass on `target` with `depth`: cleared to `background` and to the far depth.
pub fn frame_pass<'a>(
    encoder: &'a mut wgpu::CommandEncoder,
    target: &wgpu::TextureView,
    depth: &wgpu::TextureView,
    background: wgpu::Color,
) -> wgpu::RenderPass<'a> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("cloud"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: target,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(background),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: depth,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// A 2D texture of `size` to draw into (`usage` besides being a render attachment).
pub fn render_target(
    device: &wgpu::Device,
    label: &str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: usage | wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    })
}

/// A render target's pixels copied into a buffer the CPU can map (its rows padded to wgpu's 256-byte copy
/// alignment).
pub struct Readback {
    pub buffer: wgpu::Buffer,
    row_bytes: u32,
    padded_row: u32,
}

impl Readback {
    /// Records in `encoder` the copy of `texture` (4 bytes per pixel) into a new mappable buffer.
    pub fn copy(device: &wgpu::Device, encoder: &mut wgpu::CommandEncoder, texture: &wgpu::Texture) -> Self {
        let row_bytes = texture.width() * 4;
        let padded_row =
            row_bytes.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded_row) * u64::from(texture.height()),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_row),
                    rows_per_image: Some(texture.height()),
                },
            },
            texture.size(),
        );
        Self {
            buffer,
            row_bytes,
            padded_row,
        }
    }

    /// The pixel rows of the mapped buffer's `data`, top to bottom, without the padding.
    pub fn rows<'a>(&self, data: &'a [u8]) -> impl Iterator<Item = &'a [u8]> {
        let row_bytes = self.row_bytes as usize;
        data.chunks(self.padded_row as usize)
            .map(move |row| &row[..row_bytes])
    }
}
