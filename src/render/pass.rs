//! The wgpu gear pass: one pipeline built once and kept in egui-wgpu's
//! `callback_resources`, fed per frame by a paint callback with the view, the body
//! transforms and the tooth lights ([`Globals`], mirrored in `shaders/gears.wgsl`).

use std::sync::Arc;

use bytemuck::{Pod, Zeroable};
use egui_wgpu::wgpu;
use glam::{DAffine2, DVec2, Vec4};
use wgpu::util::DeviceExt;

use super::scene::{Frame, MAX_BODIES, MAX_SLOTS, Scene, Vertex};

/// The gear shader (WGSL), validated by `tests/shaders.rs`.
pub const SHADER_WGSL: &str = include_str!("../../shaders/gears.wgsl");

/// Uniforms of the pass (mirrors `Globals` in `shaders/gears.wgsl`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct Globals {
    /// Centre of the view (m) in xy, clip units per metre in zw.
    pub view: Vec4,
    /// x: line-of-action opacity.
    pub options: Vec4,
    /// Per body: translation (m) in xy, cos θ and sin θ of its rotation in zw.
    pub bodies: [Vec4; MAX_BODIES],
    /// Per body: premultiplied RGBA.
    pub colors: [Vec4; MAX_BODIES],
    /// Tooth lights, four slots per entry.
    pub lights: [Vec4; MAX_SLOTS / 4],
}

/// Body colours: carrier, ring, sun, planets.
const CARRIER_RGBA: Vec4 = Vec4::new(0.62, 0.47, 0.16, 1.0);
const RING_RGBA: Vec4 = Vec4::new(0.42, 0.43, 0.46, 1.0);
const SUN_RGBA: Vec4 = Vec4::new(0.27, 0.43, 0.78, 1.0);
const PLANET_RGBA: Vec4 = Vec4::new(0.24, 0.6, 0.36, 1.0);

/// The view of the gear pane: centre (m) and scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// The point of the gear set at the pane's centre, m.
    pub centre_m: DVec2,
    /// Scale, egui points per metre.
    pub points_per_m: f64,
}

impl View {
    /// Shows a disc of radius `extent_m` in a pane of `size_points`, with a 4 % margin.
    pub fn fit(extent_m: f64, size_points: [f32; 2]) -> Self {
        let side = f64::from(size_points[0].min(size_points[1])).max(1.0);
        Self {
            centre_m: DVec2::ZERO,
            points_per_m: side / (2.0 * extent_m * 1.04),
        }
    }

    /// World (m, y up) to screen points (y down) in a pane centred at `pane_centre`.
    pub fn to_screen(&self, pane_centre: DVec2) -> DAffine2 {
        DAffine2::from_translation(pane_centre)
            * DAffine2::from_scale(DVec2::new(self.points_per_m, -self.points_per_m))
            * DAffine2::from_translation(-self.centre_m)
    }
}

/// The rigid transform (body frame to world, m) of a body pose: x, y (m), angle (rad).
pub fn body_transform(pose: &[f64; 3]) -> DAffine2 {
    DAffine2::from_angle_translation(pose[2], DVec2::new(pose[0], pose[1]))
}

impl Globals {
    /// Uniforms for one frame of `scene` in a pane of `size_points`.
    pub fn new(frame: &Frame, view: &View, size_points: [f32; 2], line_of_action: bool) -> Self {
        let mut g = Self::zeroed();
        let size = DVec2::from(size_points.map(f64::from)).max(DVec2::ONE);
        let clip_per_m = 2.0 * view.points_per_m / size;
        g.view = Vec4::from((view.centre_m.as_vec2(), clip_per_m.as_vec2()));
        g.options = Vec4::new(if line_of_action { 0.9 } else { 0.0 }, 0.0, 0.0, 0.0);
        for (i, b) in frame.bodies.iter().take(MAX_BODIES).enumerate() {
            let t = body_transform(b);
            // The rotation's first column is (cos θ, sin θ).
            g.bodies[i] = Vec4::from((t.translation.as_vec2(), t.matrix2.x_axis.as_vec2()));
            g.colors[i] = match i {
                0 => CARRIER_RGBA,
                1 => RING_RGBA,
                2 => SUN_RGBA,
                _ => PLANET_RGBA,
            };
        }
        for (i, &l) in frame.lights.iter().take(MAX_SLOTS).enumerate() {
            g.lights[i / 4][i % 4] = l;
        }
        g
    }
}

/// The pipeline and its buffers, kept in `callback_resources`.
pub struct GearPipeline {
    pipeline: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    vertices: Option<(u64, wgpu::Buffer, u32)>,
}

impl GearPipeline {
    /// Builds the pipeline for colour target `format` with `msaa_samples` samples (the
    /// same as egui's render pass).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, msaa_samples: u32) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("gearscope gears"),
            source: wgpu::ShaderSource::Wgsl(SHADER_WGSL.into()),
        });
        let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("gearscope gears"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size_of::<Globals>() as u64),
                },
                count: None,
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("gearscope gears"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let attributes =
            wgpu::vertex_attr_array![0 => Float32x2, 1 => Uint32, 2 => Uint32, 3 => Uint32];
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("gearscope gears"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &attributes,
                })],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState {
                count: msaa_samples.max(1),
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format,
                    blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("gearscope gears uniforms"),
            contents: bytemuck::bytes_of(&Globals::zeroed()),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("gearscope gears"),
            layout: &bgl,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        Self {
            pipeline,
            uniforms,
            bind_group,
            vertices: None,
        }
    }

    /// Registers the pipeline with egui-wgpu's renderer (once, at start-up).
    pub fn register(render_state: &egui_wgpu::RenderState, msaa_samples: u32) {
        let pipeline = Self::new(
            &render_state.device,
            render_state.target_format,
            msaa_samples,
        );
        render_state
            .renderer
            .write()
            .callback_resources
            .insert(pipeline);
    }
}

/// The paint callback of one gear pane.
pub struct GearPaint {
    /// The tessellated gear set (uploaded once per scene id).
    pub scene: Arc<Scene>,
    /// The frame's uniforms: view transform, body poses, tooth lights.
    pub globals: Box<Globals>,
}

impl egui_wgpu::CallbackTrait for GearPaint {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(p) = resources.get_mut::<GearPipeline>() else {
            return Vec::new();
        };
        if p.vertices.as_ref().is_none_or(|v| v.0 != self.scene.id) {
            let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("gearscope gears vertices"),
                contents: bytemuck::cast_slice(&self.scene.vertices),
                usage: wgpu::BufferUsages::VERTEX,
            });
            p.vertices = Some((self.scene.id, buffer, self.scene.vertices.len() as u32));
        }
        queue.write_buffer(&p.uniforms, 0, bytemuck::bytes_of(self.globals.as_ref()));
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(p) = resources.get::<GearPipeline>() else {
            return;
        };
        let Some((_, buffer, count)) = &p.vertices else {
            return;
        };
        pass.set_pipeline(&p.pipeline);
        pass.set_bind_group(0, &p.bind_group, &[]);
        pass.set_vertex_buffer(0, buffer.slice(..));
        pass.draw(0..*count, 0..1);
    }
}
