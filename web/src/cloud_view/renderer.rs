//! Drawing the cloud with wgpu: WebGPU where the browser has it, WebGL2 otherwise (wgpu picks, the panel
//! says which). On WebGPU compute shaders draw the points (`point_raster.rs`: a storage buffer of
//! positions and RGBA8 colours, 16 bytes each, rewritten when a new cloud arrives and grown when it does
//! not fit) and one triangle over the target puts them on it. On WebGL2 (no compute shaders) the points are a vertex buffer
//! of the same 16-byte vertices drawn as GL point sprites (`points_gl.vert`: GLSL, as WGSL has no point
//! size), one vertex per point. Reference lines (grid, axes, the TOF board) are a vertex buffer drawn as a
//! line list, depth-tested against the points; all share the uniforms (`uniforms.rs`, `uniforms.wgsl`).

use cobotsense_core::cloud::PointCloud;

use super::bindings;
use super::point_raster::{self, POINT_BYTES, PointRaster};
use super::scene::LineVertex;
use super::uniforms::Uniforms;
use bytemuck::Zeroable;
use web_sys::HtmlCanvasElement;
use wgpu::util::DeviceExt;

const VERTEX_BYTES: u64 = 16;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// How points are coloured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColorBy {
    Rgb,
    Depth,
}

/// A vertex buffer that grows to fit what is written to it.
struct Vertices {
    label: &'static str,
    buffer: wgpu::Buffer,
    /// In vertices.
    capacity: u64,
    count: u32,
}

impl Vertices {
    fn new(device: &wgpu::Device, label: &'static str, capacity: u64) -> Self {
        Self {
            label,
            buffer: Self::allocate(device, label, capacity),
            capacity,
            count: 0,
        }
    }

    fn allocate(device: &wgpu::Device, label: &'static str, capacity: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: capacity * VERTEX_BYTES,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// Replaces the contents with `packed` (`VERTEX_BYTES` per vertex).
    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, packed: &[u8]) {
        let needed = packed.len() as u64 / VERTEX_BYTES;
        if needed > self.capacity {
            self.capacity = needed.next_power_of_two();
            self.buffer = Self::allocate(device, self.label, self.capacity);
        }
        if !packed.is_empty() {
            queue.write_buffer(&self.buffer, 0, packed);
        }
        self.count = needed as u32;
    }

    fn slice(&self) -> wgpu::BufferSlice<'_> {
        self.buffer.slice(..u64::from(self.count) * VERTEX_BYTES)
    }
}

/// One vertex as the shaders read it: position (3 x f32) and RGBA8.
fn pack(out: &mut Vec<u8>, position: &[f32; 3], rgba: [u8; 4]) {
    for v in position {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&rgba);
}

pub struct Renderer {
    surface: wgpu::Surface<'static>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: wgpu::SurfaceConfiguration,
    line_pipeline: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    /// The uniforms, for the lines and WebGL2's points.
    bind_group: wgpu::BindGroup,
    points: Points,
    lines: Vertices,
    depth_range: [f32; 2],
    depth_view: wgpu::TextureView,
    /// "webgpu" or "webgl".
    pub backend: &'static str,
}

/// Waits of ~1 ms for a readback before giving up (5 s).
const MAP_WAIT_TICKS: usize = 5000;

/// Resolves after the browser's next timer tick (the thread stays free meanwhile).
async fn next_tick() {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        if let Some(window) = web_sys::window() {
            window
                .set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, 1)
                .ok();
        }
    });
    wasm_bindgen_futures::JsFuture::from(promise).await.ok();
}

/// The view's background (the e2e and offscreen tests look for it).
pub const BACKGROUND: wgpu::Color = wgpu::Color {
    r: 0.06,
    g: 0.07,
    b: 0.09,
    a: 1.0,
};

fn depth_view(device: &wgpu::Device, width: u32, height: u32) -> wgpu::TextureView {
    let usage = wgpu::TextureUsages::empty();
    bindings::render_target(device, "cloud depth", (width, height), DEPTH_FORMAT, usage)
        .create_view(&wgpu::TextureViewDescriptor::default())
}

/// Makes `canvas`'s WebGL2 context before wgpu asks for it (a canvas keeps the options of its first
/// request): opaque (the browser composites it without blending), without the default framebuffer's
/// depth and stencil buffers (wgpu draws into its own framebuffer and copies it over) and unsmoothed, as
/// wgpu would ask.
fn opaque_webgl2(canvas: &HtmlCanvasElement) {
    let options = js_sys::Object::new();
    for (key, value) in [
        ("alpha", false),
        ("depth", false),
        ("stencil", false),
        ("antialias", false),
    ] {
        js_sys::Reflect::set(&options, &key.into(), &value.into()).ok();
    }
    canvas.get_context_with_context_options("webgl2", &options).ok();
}

/// Where the points are and how they are drawn, by backend.
enum Points {
    /// WebGPU: drawn by compute shaders (no point size in WGSL, and a point is too small to be worth two
    /// triangles).
    Raster(PointRaster),
    /// WebGL2: a vertex buffer, one GL point sprite per point (`points_gl.vert`), as three.js draws them.
    Sprites {
        pipeline: wgpu::RenderPipeline,
        vertices: Vertices,
    },
}

impl Renderer {
    /// A renderer on `canvas` with WebGPU where the browser has it, else WebGL2.
    pub async fn new(canvas: HtmlCanvasElement) -> Result<Self, String> {
        // What `wgpu::util::new_instance_with_webgpu_detection` decides, asked once: the GL-only path
        // also makes the canvas' context first (`with_backends`).
        if !wgpu::util::is_browser_webgpu_supported().await {
            return Self::with_backends(canvas, wgpu::Backends::GL).await;
        }
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
        Self::with_instance(instance, canvas).await
    }

    /// A renderer on `canvas` with only `backends` (`BROWSER_WEBGPU` or `GL`): the tests of each.
    pub async fn with_backends(canvas: HtmlCanvasElement, backends: wgpu::Backends) -> Result<Self, String> {
        let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
        descriptor.backends = backends;
        if backends == wgpu::Backends::GL {
            opaque_webgl2(&canvas);
        }
        Self::with_instance(wgpu::Instance::new(descriptor), canvas).await
    }

    async fn with_instance(instance: wgpu::Instance, canvas: HtmlCanvasElement) -> Result<Self, String> {
        let (width, height) = (canvas.width().max(1), canvas.height().max(1));
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
            .map_err(|e| format!("no drawing surface: {e}"))?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                compatible_surface: Some(&surface),
                ..Default::default()
            })
            .await
            .map_err(|e| format!("no GPU adapter (WebGPU or WebGL2): {e}"))?;
        let backend = match adapter.get_info().backend {
            wgpu::Backend::BrowserWebGpu => "webgpu",
            _ => "webgl",
        };
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("cobotsense cloud"),
                required_limits: if backend == "webgpu" {
                    point_raster::required_limits(&adapter.limits())
                } else {
                    wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits())
                },
                ..Default::default()
            })
            .await
            .map_err(|e| format!("no GPU device: {e}"))?;
        let mut config = surface
            .get_default_config(&adapter, width, height)
            .ok_or("the surface does not fit this adapter")?;
        let capabilities = surface.get_capabilities(&adapter);
        if let Some(linear) = capabilities.formats.iter().find(|f| !f.is_srgb()) {
            config.format = *linear;
        }
        surface.configure(&device, &config);
        let shader = bindings::module(&device, "cloud shader", include_str!("shader.wgsl"));
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cloud uniforms"),
            entries: &[bindings::uniforms(wgpu::ShaderStages::VERTEX)],
        });
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cloud uniforms"),
            contents: bytemuck::bytes_of(&Uniforms::zeroed()),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cloud uniforms"),
            layout: &layout,
            entries: &[bindings::entry(0, uniforms.as_entire_binding())],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cloud"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Unorm8x4];
        // The lines' vertices, and the points' on WebGL2: position and RGBA8.
        let vertex_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: VERTEX_BYTES,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &attributes,
        })];
        let make_pipeline = |label,
                             (module, entry_point): (&wgpu::ShaderModule, &str),
                             buffers: &[Option<wgpu::VertexBufferLayout>],
                             topology| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some(entry_point),
                    compilation_options: Default::default(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(config.format.into())],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let depth_view = depth_view(&device, config.width, config.height);
        let points = if backend == "webgl" {
            let sprites = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("cloud point sprites"),
                source: wgpu::ShaderSource::Glsl {
                    shader: include_str!("points_gl.vert").into(),
                    stage: wgpu::naga::ShaderStage::Vertex,
                    defines: &[],
                },
            });
            Points::Sprites {
                pipeline: make_pipeline(
                    "cloud points (sprites)",
                    (&sprites, "main"),
                    &vertex_buffers,
                    wgpu::PrimitiveTopology::PointList,
                ),
                vertices: Vertices::new(&device, "cloud points", 1 << 16),
            }
        } else {
            let size = (config.width, config.height);
            Points::Raster(PointRaster::new(
                &device,
                &uniforms,
                size,
                config.format,
                DEPTH_FORMAT,
            ))
        };
        let line_pipeline = make_pipeline(
            "scene lines",
            (&shader, "vs_line"),
            &vertex_buffers,
            wgpu::PrimitiveTopology::LineList,
        );
        let lines = Vertices::new(&device, "scene lines", 1 << 10);
        Ok(Self {
            surface,
            device,
            queue,
            config,
            line_pipeline,
            uniforms,
            bind_group,
            points,
            lines,
            depth_range: [0.0, 1.0],
            depth_view,
            backend,
        })
    }

    /// Puts `cloud` on the GPU (WebGPU's texture or WebGL2's vertex buffer, grown when needed); returns
    /// how many of its points are drawn: all, or on WebGPU an even sample where the cloud is larger than
    /// the device's textures can hold.
    pub fn upload(&mut self, cloud: &PointCloud, packed: &mut Vec<u8>) -> usize {
        let every = match self.points {
            Points::Raster(_) => point_raster::sampling(&self.device, cloud.len()),
            Points::Sprites { .. } => 1,
        };
        let shown = cloud.len().div_ceil(every);
        packed.clear();
        packed.reserve(shown * POINT_BYTES);
        for (p, c) in cloud.positions.iter().zip(&cloud.colors).step_by(every) {
            pack(packed, p, [c[0], c[1], c[2], 255]);
        }
        if let Some((lo, hi)) = cloud.bounds() {
            self.depth_range = [lo[2], hi[2]];
        }
        match &mut self.points {
            Points::Sprites { vertices, .. } => {
                vertices.write(&self.device, &self.queue, packed);
                vertices.count as usize
            }
            Points::Raster(raster) => raster.write(&self.device, &self.queue, packed) as usize,
        }
    }

    /// Replaces the reference lines (pairs of vertices).
    pub fn upload_lines(&mut self, lines: &[LineVertex], packed: &mut Vec<u8>) {
        packed.clear();
        for v in lines {
            pack(packed, &v.position, v.color);
        }
        self.lines.write(&self.device, &self.queue, packed);
    }

    pub fn resize(&mut self, width: u32, height: u32) {
        let (width, height) = (width.max(1), height.max(1));
        if (width, height) == (self.config.width, self.config.height) {
            return;
        }
        self.config.width = width;
        self.config.height = height;
        self.surface.configure(&self.device, &self.config);
        self.depth_view = depth_view(&self.device, width, height);
        if let Points::Raster(raster) = &mut self.points {
            raster.resize(&self.device, (width, height));
        }
    }

    /// The frame's uniforms: the view, the target size, point size, colouring, depth range.
    fn write_uniforms(&self, view_proj: &[f32; 16], point_size_px: f32, color_by: ColorBy) {
        let uniforms = Uniforms::new(
            view_proj,
            [self.config.width as f32, self.config.height as f32],
            point_size_px,
            color_by == ColorBy::Depth,
            self.depth_range,
            self.config.format.is_srgb(),
        );
        self.queue
            .write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
    }

    /// The points and lines drawn into `target` (the canvas' frame, or an offscreen texture).
    fn encode(&self, encoder: &mut wgpu::CommandEncoder, target: &wgpu::TextureView) {
        if let Points::Raster(raster) = &self.points {
            raster.encode(encoder);
        }
        let mut pass = bindings::frame_pass(encoder, target, &self.depth_view, BACKGROUND);
        match &self.points {
            Points::Raster(raster) => raster.resolve(&mut pass),
            Points::Sprites { pipeline, vertices } if vertices.count > 0 => {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &self.bind_group, &[]);
                pass.set_vertex_buffer(0, vertices.slice());
                pass.draw(0..vertices.count, 0..1);
            }
            Points::Sprites { .. } => {}
        }
        if self.lines.count > 0 {
            pass.set_pipeline(&self.line_pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_vertex_buffer(0, self.lines.slice());
            pass.draw(0..self.lines.count, 0..1);
        }
    }

    /// Draws the cloud as seen through `view_proj` on the canvas.
    pub fn render(
        &mut self,
        view_proj: &[f32; 16],
        point_size_px: f32,
        color_by: ColorBy,
    ) -> Result<(), String> {
        self.write_uniforms(view_proj, point_size_px, color_by);
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame) | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => {
                frame
            }
            other => {
                self.surface.configure(&self.device, &self.config);
                return Err(format!("no frame to draw on ({other:?})"));
            }
        };
        let view = frame.texture.create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
        self.encode(&mut encoder, &view);
        self.queue.submit([encoder.finish()]);
        self.queue.present(frame);
        Ok(())
    }

    /// Draws the same picture into an offscreen texture of the canvas' size and reads it back: RGBA
    /// rows, top to bottom (tests check the pipeline's output pixel by pixel).
    pub async fn render_to_rgba(
        &mut self,
        view_proj: &[f32; 16],
        point_size_px: f32,
        color_by: ColorBy,
    ) -> Result<Vec<u8>, String> {
        self.write_uniforms(view_proj, point_size_px, color_by);
        let (width, height) = (self.config.width, self.config.height);
        let texture = bindings::render_target(
            &self.device,
            "offscreen cloud",
            (width, height),
            self.config.format,
            wgpu::TextureUsages::COPY_SRC,
        );
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
        self.encode(
            &mut encoder,
            &texture.create_view(&wgpu::TextureViewDescriptor::default()),
        );
        let readback = bindings::Readback::copy(&self.device, &mut encoder, &texture);
        self.queue.submit([encoder.finish()]);
        let slice = readback.buffer.slice(..);
        let mapped: std::rc::Rc<std::cell::RefCell<Option<Result<(), String>>>> = std::rc::Rc::default();
        let done = mapped.clone();
        slice.map_async(wgpu::MapMode::Read, move |result| {
            *done.borrow_mut() = Some(result.map_err(|error| error.to_string()));
        });
        // WebGPU maps from the browser's event loop; WebGL2 when the device is polled. Either way the
        // page's thread must not block: poll, then yield to the event loop, until the mapping is done.
        for _ in 0..MAP_WAIT_TICKS {
            self.device.poll(wgpu::PollType::Poll).ok();
            if mapped.borrow().is_some() {
                break;
            }
            next_tick().await;
        }
        match mapped.borrow_mut().take() {
            Some(Ok(())) => {}
            Some(Err(error)) => return Err(format!("cannot read the offscreen image back: {error}")),
            None => return Err("the offscreen image was not read back within 5 s".into()),
        }
        let bgra = matches!(
            self.config.format,
            wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
        );
        let mut rgba = Vec::with_capacity((width * height * 4) as usize);
        {
            let data = slice
                .get_mapped_range()
                .map_err(|error| format!("the readback buffer is not mapped: {error:?}"))?;
            for row in readback.rows(&data) {
                for px in row.chunks_exact(4) {
                    rgba.extend_from_slice(&if bgra {
                        [px[2], px[1], px[0], px[3]]
                    } else {
                        [px[0], px[1], px[2], px[3]]
                    });
                }
            }
        }
        readback.buffer.unmap();
        Ok(rgba)
    }
}
