//! WebGPU's points, drawn by compute shaders (`point_raster.wgsl`) rather than as triangles: a pass keeps
//! each pixel's nearest depth with an atomic max, a second writes the colour of the point that holds it,
//! and one triangle over the render target puts the result on it with its depth (`point_resolve.wgsl`),
//! so the reference lines drawn after it are hidden behind nearer points. Point clouds are millions of
//! primitives a few pixels wide: as two triangles each, most of the rasteriser's work is setting up
//! triangles, and a software GPU (SwiftShader, in CI and on machines without a GPU) took 2.5 s for
//! 2 000 000 points where three.js's GL point sprites took ~0.9 s; drawn this way, 0.55 s
//! (`scripts/bench_cloud_view.sh`, BENCHMARKS.md). WebGL2 has no compute shaders and draws point sprites
//! (`renderer.rs`).
//!
//! The points live in a storage buffer, one `vec4<u32>` each (x, y, z as f32 bits, RGBA8), rewritten when
//! a new cloud arrives and grown when it does not fit; the depth and colour buffers hold one `u32` per
//! pixel of the render target.

use super::bindings::{entry, module, storage, uniforms};

/// Bytes per point.
pub const POINT_BYTES: usize = 16;
/// Points per workgroup (`WORKGROUP` in `point_raster.wgsl`).
const WORKGROUP: u32 = 128;
/// The limits WebGPU's point drawing needs: compute shaders and storage buffers (three in the compute
/// stage, two in the fragment stage), with the adapter's largest buffers and textures.
pub fn required_limits(adapter: &wgpu::Limits) -> wgpu::Limits {
    wgpu::Limits {
        max_storage_buffer_binding_size: adapter.max_storage_buffer_binding_size,
        max_buffer_size: adapter.max_buffer_size,
        ..wgpu::Limits::downlevel_defaults().using_resolution(adapter.clone())
    }
}

/// The most points one buffer can hold on `device`.
pub fn capacity(device: &wgpu::Device) -> usize {
    let limits = device.limits();
    let bytes = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
    usize::try_from(bytes).unwrap_or(usize::MAX) / POINT_BYTES
}

/// Every how-many-th of `points` points is drawn on `device` (1: all; more: the cloud is larger than one
/// buffer can hold, and the view shows an even sample of it).
pub fn sampling(device: &wgpu::Device, points: usize) -> usize {
    points.div_ceil(capacity(device).max(1)).max(1)
}

/// One buffer per pixel of a `width` x `height` target.
fn per_pixel(device: &wgpu::Device, label: &str, (width, height): (u32, u32)) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: u64::from(width.max(1)) * u64::from(height.max(1)) * 4,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

pub struct PointRaster {
    uniforms: wgpu::Buffer,
    points: wgpu::Buffer,
    /// Points written (the first `count` of `points`).
    pub count: u32,
    size: (u32, u32),
    depth: wgpu::Buffer,
    color: wgpu::Buffer,
    depth_pipeline: wgpu::ComputePipeline,
    color_pipeline: wgpu::ComputePipeline,
    resolve_pipeline: wgpu::RenderPipeline,
    compute_layout: wgpu::BindGroupLayout,
    resolve_layout: wgpu::BindGroupLayout,
    /// Made again when a buffer is (`None` while there are no points).
    compute_bind: Option<wgpu::BindGroup>,
    resolve_bind: wgpu::BindGroup,
}

impl PointRaster {
    /// Point drawing for a `size` target of `format` with `depth_format` depth, reading `uniforms`.
    pub fn new(
        device: &wgpu::Device,
        uniform_block: &wgpu::Buffer,
        size: (u32, u32),
        format: wgpu::TextureFormat,
        depth_format: wgpu::TextureFormat,
    ) -> Self {
        let compute = wgpu::ShaderStages::COMPUTE;
        let compute_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cloud point raster"),
            entries: &[
                uniforms(compute),
                storage(true, 1, compute),
                storage(false, 2, compute),
                storage(false, 3, compute),
            ],
        });
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let resolve_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cloud point resolve"),
            entries: &[
                uniforms(fragment),
                storage(true, 1, fragment),
                storage(true, 2, fragment),
            ],
        });
        let raster = module(device, "cloud point raster", include_str!("point_raster.wgsl"));
        let compute_pipeline = |entry_point| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry_point),
                layout: Some(&device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some("cloud point raster"),
                    bind_group_layouts: &[Some(&compute_layout)],
                    immediate_size: 0,
                })),
                module: &raster,
                entry_point: Some(entry_point),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        let (depth_pipeline, color_pipeline) =
            (compute_pipeline("depth_pass"), compute_pipeline("color_pass"));
        let resolve_pipeline = resolve_pipeline(device, &resolve_layout, format, depth_format);
        let depth = per_pixel(device, "cloud pixel depths", size);
        let color = per_pixel(device, "cloud pixel colours", size);
        let resolve_bind = Self::resolve_bind(device, &resolve_layout, uniform_block, &depth, &color);
        Self {
            uniforms: uniform_block.clone(),
            points: Self::allocate(device, 1),
            count: 0,
            size,
            depth,
            color,
            depth_pipeline,
            color_pipeline,
            resolve_pipeline,
            compute_layout,
            resolve_layout,
            compute_bind: None,
            resolve_bind,
        }
    }

    fn allocate(device: &wgpu::Device, capacity: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cloud points"),
            size: capacity * POINT_BYTES as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    fn resolve_bind(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        uniforms: &wgpu::Buffer,
        depth: &wgpu::Buffer,
        color: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cloud point resolve"),
            layout,
            entries: &[
                entry(0, uniforms.as_entire_binding()),
                entry(1, depth.as_entire_binding()),
                entry(2, color.as_entire_binding()),
            ],
        })
    }

    /// The compute passes' bind group: the points written so far (the shaders take their count from the
    /// binding's length), the per-pixel buffers.
    fn bind_points(&mut self, device: &wgpu::Device) {
        self.compute_bind =
            std::num::NonZeroU64::new(u64::from(self.count) * POINT_BYTES as u64).map(|bytes| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("cloud point raster"),
                    layout: &self.compute_layout,
                    entries: &[
                        entry(0, self.uniforms.as_entire_binding()),
                        entry(
                            1,
                            wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                                buffer: &self.points,
                                offset: 0,
                                size: Some(bytes),
                            }),
                        ),
                        entry(2, self.depth.as_entire_binding()),
                        entry(3, self.color.as_entire_binding()),
                    ],
                })
            });
    }

    /// Replaces the points with `packed` (`POINT_BYTES` per point, at most what one buffer holds); returns
    /// how many there are.
    pub fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, packed: &[u8]) -> u32 {
        let most = capacity(device);
        let points = (packed.len() / POINT_BYTES).min(most);
        if (points * POINT_BYTES) as u64 > self.points.size() {
            self.points = Self::allocate(device, points.next_power_of_two().min(most) as u64);
        }
        if points > 0 {
            queue.write_buffer(&self.points, 0, &packed[..points * POINT_BYTES]);
        }
        self.count = u32::try_from(points).unwrap_or(u32::MAX);
        self.bind_points(device);
        self.count
    }

    /// Fits the per-pixel buffers to a `size` render target.
    pub fn resize(&mut self, device: &wgpu::Device, size: (u32, u32)) {
        if size == self.size {
            return;
        }
        self.size = size;
        self.depth = per_pixel(device, "cloud pixel depths", size);
        self.color = per_pixel(device, "cloud pixel colours", size);
        self.resolve_bind = Self::resolve_bind(
            device,
            &self.resolve_layout,
            &self.uniforms,
            &self.depth,
            &self.color,
        );
        self.bind_points(device);
    }

    /// The two compute passes of a frame, before the render pass that resolves them; nothing without points.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder) {
        let Some(bind) = &self.compute_bind else {
            return;
        };
        encoder.clear_buffer(&self.depth, 0, None);
        let groups = self.count.div_ceil(WORKGROUP);
        let (x, y) = (
            groups.min(MAX_GROUPS_PER_DIMENSION),
            groups.div_ceil(MAX_GROUPS_PER_DIMENSION),
        );
        for (label, pipeline) in [
            ("cloud depths", &self.depth_pipeline),
            ("cloud colours", &self.color_pipeline),
        ] {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(label),
                timestamp_writes: None,
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, bind, &[]);
            pass.dispatch_workgroups(x, y, 1);
        }
    }

    /// Puts the drawn points on the render pass' target (its colour and depth).
    pub fn resolve(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.compute_bind.is_none() {
            return;
        }
        pass.set_pipeline(&self.resolve_pipeline);
        pass.set_bind_group(0, &self.resolve_bind, &[]);
        pass.draw(0..3, 0..1);
    }
}

/// Workgroups per dimension of a dispatch: WebGPU's guaranteed 65 535 (`downlevel_defaults`); larger
/// clouds take more rows of workgroups (`point_index` in the shader).
const MAX_GROUPS_PER_DIMENSION: u32 = wgpu::Limits::downlevel_defaults().max_compute_workgroups_per_dimension;

fn resolve_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    format: wgpu::TextureFormat,
    depth_format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    let module = module(device, "cloud point resolve", include_str!("point_resolve.wgsl"));
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("cloud point resolve"),
        layout: Some(&device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cloud point resolve"),
            bind_group_layouts: &[Some(layout)],
            immediate_size: 0,
        })),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_cover"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: Some(wgpu::DepthStencilState {
            format: depth_format,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Always),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_resolve"),
            compilation_options: Default::default(),
            targets: &[Some(format.into())],
        }),
        multiview_mask: None,
        cache: None,
    })
}
