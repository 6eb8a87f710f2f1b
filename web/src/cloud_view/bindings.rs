//! The bind group entries the 3D view's pipelines are made of (`renderer.rs`, `point_raster.rs`): the
//! uniform block at binding 0 of every layout, storage buffers, and entries of a bind group.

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
