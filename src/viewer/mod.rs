//! `duality view`: a window that shows the render converging, computed by the same wavefront
//! pipeline as `duality render`. Two renderers with independent seeds accumulate the even and
//! odd samples (their difference is the reference-free error estimate); the GPU tonemaps their
//! mean into a texture that egui draws, so no frame reads the image back to the CPU.

mod display;
pub mod state;

use crate::cli::SettingsArgs;
use crate::film::{read_exr, write_image};
use crate::gpu::Gpu;
use crate::metrics;
use crate::render::{strategy_of, Integrator, MisHeuristic, RenderSettings, Renderer};
use crate::scene::Scene;
use anyhow::{anyhow, bail, Context, Result};
use display::Display;
use glam::Vec3;
use state::{Action, Effect, ViewerState};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowId};

#[derive(clap::Args)]
pub struct ViewArgs {
    scene: PathBuf,
    /// Reference EXR for the relMSE curve (same size as the render).
    #[arg(long)]
    reference: Option<PathBuf>,
    #[command(flatten)]
    settings: SettingsArgs,
    /// Window size in logical pixels (independent of the render resolution).
    #[arg(long, default_value_t = 1100)]
    window_width: u32,
    #[arg(long, default_value_t = 700)]
    window_height: u32,
    /// Close after this many frames (for scripted runs and tests).
    #[arg(long)]
    frames: Option<u32>,
    /// Before closing, write the frame's displayed image (the render, as tonemapped) to this PNG.
    #[arg(long)]
    capture: Option<PathBuf>,
    /// Before closing, write the whole window as presented (UI included) to this PNG.
    #[arg(long)]
    capture_window: Option<PathBuf>,
}

/// GPU time the renderer may take per frame: the UI stays at about 30 frames/s.
const FRAME_BUDGET: f64 = 1.0 / 30.0;
/// While the camera moves the preview renders at this fraction of the resolution.
const PREVIEW_SCALE: f32 = 0.25;
const PLOT_INTERVAL: Duration = Duration::from_millis(500);

pub fn run(args: ViewArgs) -> Result<()> {
    let base = args.settings.settings()?;
    // Everything that can fail on input fails before a window opens, as in `render`.
    let scene = crate::cli::load_scene(&args.scene)?;
    let camera = scene.camera(base.camera.as_deref())?;
    let reference = match &args.reference {
        Some(p) => {
            let (w, h, px) = read_exr(p)?;
            if (w, h) != (base.width, base.height) {
                bail!("{}: the reference is {w}×{h}; view at --width {w} --height {h}", p.display());
            }
            Some(px)
        }
        None => None,
    };
    let event_loop = EventLoop::new().map_err(|e| anyhow!("cannot open a window (no display? {e})"))?;
    let (lo, hi) = scene.bounds();
    let state = ViewerState::new(base.integrator, base.max_depth, camera, 0.5 * (lo + hi));
    let mut app = App { args, base, scene, reference, state, running: None, error: None };
    event_loop.run_app(&mut app).map_err(|e| anyhow!("window event loop failed: {e}"))?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

struct App {
    args: ViewArgs,
    base: RenderSettings,
    scene: Scene,
    reference: Option<Vec<Vec3>>,
    state: ViewerState,
    running: Option<Running>,
    error: Option<anyhow::Error>,
}

/// Two half-buffer renderers of the current settings and what displays them.
struct Halves {
    renderers: [Renderer; 2],
    display: Display,
}

struct Running {
    window: Arc<Window>,
    gpu: Gpu,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    egui_ctx: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    full: Halves,
    preview: Option<Halves>,
    /// Full-resolution image's texture in egui, and the preview's.
    texture: egui::TextureId,
    preview_texture: Option<egui::TextureId>,
    /// Paths per frame and per half-buffer, adapted to the frame budget.
    paths_per_frame: u32,
    render_seconds: f64,
    last_move: Option<Instant>,
    last_plot: Instant,
    started: Instant,
    frames: u32,
    message: String,
}

impl App {
    fn settings(&self, scale: f32) -> RenderSettings {
        let s = self.state.resolution_scale * scale;
        RenderSettings {
            width: ((self.base.width as f32 * s).round() as u32).max(1),
            height: ((self.base.height as f32 * s).round() as u32).max(1),
            integrator: self.state.integrator,
            max_depth: self.state.max_depth,
            mis: self.state.mis,
            strategy_depth: self.state.integrator.bidirectional_camera().then_some(2),
            // The density is BDPT's alone (VCM's cache connects each light subpath once).
            connection_density: if self.state.integrator == Integrator::Bdpt { self.base.connection_density } else { None },
            ..self.base.clone()
        }
    }

    fn halves(&self, gpu: &Gpu, scale: f32) -> Result<Halves> {
        let s = self.settings(scale);
        let mut a = Renderer::new(gpu, &self.scene, s.clone())?;
        let mut b = Renderer::new(gpu, &self.scene, RenderSettings { seed: s.seed.wrapping_add(1), ..s })?;
        a.set_camera(self.state.camera.clone());
        b.set_camera(self.state.camera.clone());
        let display = Display::new(gpu, &a)?;
        Ok(Halves { renderers: [a, b], display })
    }

    fn start(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let attrs = Window::default_attributes()
            .with_title(format!("duality — {}", self.args.scene.display()))
            .with_inner_size(winit::dpi::LogicalSize::new(self.args.window_width, self.args.window_height));
        let window = Arc::new(event_loop.create_window(attrs).context("cannot create a window")?);
        let instance = Gpu::instance();
        let surface = instance.create_surface(window.clone()).context("cannot create a surface for the window")?;
        let gpu = Gpu::for_surface(&instance, &surface)?;
        let size = window.inner_size();
        let caps = surface.get_capabilities(&gpu.adapter);
        // egui wants a non-sRGB (gamma-space) target.
        let format = caps.formats.iter().copied().find(|f| !f.is_srgb()).or(caps.formats.first().copied()).context("the surface has no formats")?;
        // COPY_SRC where the surface allows it, so the presented frame can be captured.
        let copy = caps.usages.contains(wgpu::TextureUsages::COPY_SRC);
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | if copy { wgpu::TextureUsages::COPY_SRC } else { wgpu::TextureUsages::empty() },
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&gpu.device, &config);
        let egui_ctx = egui::Context::default();
        egui_ctx.set_fonts(ui_fonts());
        let egui_state = egui_winit::State::new(egui_ctx.clone(), egui::ViewportId::ROOT, &window, Some(window.scale_factor() as f32), None, None);
        let mut egui_renderer = egui_wgpu::Renderer::new(&gpu.device, format, egui_wgpu::RendererOptions::default());
        let full = self.halves(&gpu, 1.0)?;
        let texture = egui_renderer.register_native_texture(&gpu.device, &full.display.view, wgpu::FilterMode::Linear);
        self.running = Some(Running {
            window,
            gpu,
            surface,
            config,
            egui_ctx,
            egui_state,
            egui_renderer,
            full,
            preview: None,
            texture,
            preview_texture: None,
            paths_per_frame: 4096,
            render_seconds: 0.0,
            last_move: None,
            last_plot: Instant::now(),
            started: Instant::now(),
            frames: 0,
            message: String::new(),
        });
        Ok(())
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        self.error = Some(e);
        event_loop.exit();
    }

    /// One frame: UI, actions, as much rendering as fits the budget, display, present.
    fn frame(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let Some(mut r) = self.running.take() else { return Ok(()) };
        let result = self.frame_inner(&mut r, event_loop);
        self.running = Some(r);
        result
    }

    fn frame_inner(&mut self, r: &mut Running, event_loop: &ActiveEventLoop) -> Result<()> {
        let raw = r.egui_state.take_egui_input(&r.window);
        let mut actions = Vec::new();
        let mut save = false;
        let moving = r.last_move.is_some_and(|t| t.elapsed() < Duration::from_millis(150));
        let shown = if moving { r.preview_texture.unwrap_or(r.texture) } else { r.texture };
        let mut output = r.egui_ctx.run_ui(raw, |ui| {
            ui_panel(ui, &self.state, r, &mut actions, &mut save, &self.reference);
            let set = &r.full.renderers[0].settings;
            ui_image(ui, set.width as f32 / set.height as f32, shown, &mut actions);
        });
        r.egui_state.handle_platform_output(&r.window, output.platform_output);
        for a in actions {
            let camera_move = matches!(a, Action::Orbit(..) | Action::Pan(..) | Action::Zoom(..) | Action::Fly(..));
            match self.state.apply(a) {
                Effect::None => {}
                Effect::Reset => {
                    for h in std::iter::once(&mut r.full).chain(r.preview.as_mut()) {
                        for rr in &mut h.renderers {
                            rr.set_camera(self.state.camera.clone());
                        }
                    }
                    r.render_seconds = 0.0;
                    if camera_move {
                        r.last_move = Some(Instant::now());
                        if r.preview.is_none() {
                            let p = self.halves(&r.gpu, PREVIEW_SCALE)?;
                            r.preview_texture = Some(r.egui_renderer.register_native_texture(&r.gpu.device, &p.display.view, wgpu::FilterMode::Nearest));
                            r.preview = Some(p);
                        }
                    }
                }
                Effect::Rebuild => {
                    r.full = self.halves(&r.gpu, 1.0)?;
                    r.egui_renderer.free_texture(&r.texture);
                    r.texture = r.egui_renderer.register_native_texture(&r.gpu.device, &r.full.display.view, wgpu::FilterMode::Linear);
                    if let Some(t) = r.preview_texture.take() {
                        r.egui_renderer.free_texture(&t);
                    }
                    r.preview = None;
                    r.render_seconds = 0.0;
                    r.paths_per_frame = 4096;
                }
            }
        }
        // Render what fits the frame budget: the preview while the camera moves, else the full image.
        if !self.state.paused {
            let target = match (&mut r.preview, moving) {
                (Some(p), true) => p,
                _ => &mut r.full,
            };
            let t0 = Instant::now();
            for rr in &mut target.renderers {
                rr.render_paths(r.paths_per_frame);
            }
            for rr in &target.renderers {
                rr.wait()?;
            }
            let dt = t0.elapsed().as_secs_f64();
            if !moving {
                r.render_seconds += dt;
                // Next frame's share: aim at the budget, change by at most 2× per frame.
                let want = (r.paths_per_frame as f64 * FRAME_BUDGET / dt.max(1e-4)).round() as u32;
                r.paths_per_frame = want.clamp((r.paths_per_frame / 2).max(256), (r.paths_per_frame * 2).min(1 << 24));
            }
        }
        for h in std::iter::once(&mut r.full).chain(r.preview.as_mut()) {
            let strategy = self.state.strategy.filter(|(k, _)| (*k as u32) < 2 * h.renderers[0].strategy_count());
            h.display.update(&r.gpu, &h.renderers, strategy, self.state.exposure)?;
        }
        // Plot between passes only (mid-pass, pixels differ in sample count).
        let between = r.full.renderers.iter().all(|rr| rr.cursor == 0);
        if !moving && between && r.last_plot.elapsed() >= PLOT_INTERVAL && r.full.renderers[1].samples > 0 {
            r.last_plot = Instant::now();
            let (a, b) = (r.full.renderers[0].film()?.mean(), r.full.renderers[1].film()?.mean());
            let estimate = metrics::two_half_rel_mse(&a, &b);
            let against = self.reference.as_ref().filter(|rf| rf.len() == a.len()).map(|rf| {
                let m: Vec<Vec3> = a.iter().zip(&b).map(|(x, y)| 0.5 * (*x + *y)).collect();
                metrics::rel_mse(&m, rf)
            });
            self.state.plot.push(r.render_seconds, estimate, against);
        }
        if save {
            r.message = match save_image(&r.full, &self.scene, &r.gpu.describe(), r.render_seconds) {
                Ok(m) => m,
                Err(e) => format!("save failed: {e:#}"),
            };
        }
        // Paint egui into the window: its texture updates first (they must be applied even when
        // no frame can be acquired), then the frame.
        let mut textures = std::mem::take(&mut output.textures_delta);
        for (id, deltas) in textures.set.drain() {
            for delta in deltas {
                r.egui_renderer.update_texture(&r.gpu.device, &r.gpu.queue, id, &delta);
            }
        }
        let free: Vec<egui::TextureId> = textures.free.drain().collect();
        for id in &free {
            r.egui_renderer.free_texture(id);
        }
        let frame = match r.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f) | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                r.surface.configure(&r.gpu.device, &r.config);
                return Ok(());
            }
            _ => return Ok(()),
        };
        let view = frame.texture.create_view(&Default::default());
        let ppp = r.egui_ctx.pixels_per_point();
        let jobs = r.egui_ctx.tessellate(output.shapes, ppp);
        let screen = egui_wgpu::ScreenDescriptor { size_in_pixels: [r.config.width, r.config.height], pixels_per_point: ppp };
        let mut enc = r.gpu.device.create_command_encoder(&Default::default());
        let extra = r.egui_renderer.update_buffers(&r.gpu.device, &r.gpu.queue, &mut enc, &jobs, &screen);
        {
            let pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color { r: 0.08, g: 0.08, b: 0.09, a: 1.0 }), store: wgpu::StoreOp::Store },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            r.egui_renderer.render(&mut pass.forget_lifetime(), &jobs, &screen);
        }
        r.gpu.queue.submit(extra.into_iter().chain([enc.finish()]));
        let last = self.args.frames.is_some_and(|n| r.frames + 1 >= n);
        if let (true, Some(path)) = (last, &self.args.capture_window) {
            display::capture_texture(&r.gpu, &frame.texture, path)?;
        }
        r.window.pre_present_notify();
        r.gpu.queue.present(frame);
        Gpu::take_error(&r.gpu.errors)?;
        r.frames += 1;
        if self.args.frames.is_some_and(|n| r.frames >= n) {
            if let Some(path) = &self.args.capture {
                r.full.display.capture(&r.gpu, path)?;
            }
            event_loop.exit();
        }
        Ok(())
    }
}

/// egui's bundled fonts are not in the registry at 0.38 (epaint_default_fonts 0.38 is missing),
/// so the UI uses DejaVu Sans Mono, shipped in assets/fonts with its licence.
fn ui_fonts() -> egui::FontDefinitions {
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert("dejavu".into(), Arc::new(egui::FontData::from_static(include_bytes!("../../assets/fonts/DejaVuSansMono.ttf"))));
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts.families.insert(family, vec!["dejavu".into()]);
    }
    fonts
}

fn save_image(h: &Halves, scene: &Scene, adapter: &str, seconds: f64) -> Result<String> {
    let (a, b) = (h.renderers[0].film()?, h.renderers[1].film()?);
    let (wa, wb) = (a.spp as f32, b.spp as f32);
    let mean: Vec<Vec3> = a.mean().iter().zip(b.mean()).map(|(x, y)| (*x * wa + y * wb) / (wa + wb).max(1.0)).collect();
    let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    let base = PathBuf::from(format!("duality-view-{stamp}"));
    // The two halves use seeds s and s + 1: no single sample range (merge refuses the file).
    let s = &h.renderers[0].settings;
    let mut meta = crate::cli::shares::render_meta(&scene.path, s, a.spp + b.spp, seconds, adapter)?;
    meta.insert("kind".into(), "viewer".into());
    meta.insert("samples".into(), format!("two halves of {} and {} with seeds {} and {}", a.spp, b.spp, s.seed, s.seed.wrapping_add(1)));
    crate::film::exr_io::write_exr(&base.with_extension("exr"), a.width, a.height, crate::film::exr_io::rgb_channels("", &mean, ["R", "G", "B"]), &meta)?;
    write_image(&base.with_extension("png"), a.width, a.height, &mean, 0.0)?;
    Ok(format!("saved {}.exr and .png ({} spp)", base.display(), a.spp + b.spp))
}

fn ui_panel(ui: &mut egui::Ui, s: &ViewerState, r: &Running, actions: &mut Vec<Action>, save: &mut bool, reference: &Option<Vec<Vec3>>) {
    egui::Panel::left("controls").resizable(false).exact_size(290.0).show(ui, |ui| {
        let h = &r.full.renderers;
        let spp = h[0].samples + h[1].samples;
        let px = (h[0].settings.width * h[0].settings.height) as f64;
        ui.heading("Duality");
        ui.label(format!("{} spp   {:.1} s", spp, r.render_seconds));
        ui.label(format!("{} samples/s", crate::cli::si(px * spp as f64 / r.render_seconds.max(1e-9))));
        ui.label(format!("{}×{}   {}", h[0].settings.width, h[0].settings.height, s.integrator));
        if let Some((iteration, radius)) = h[0].merge_radius() {
            ui.label(format!("merge radius {radius:.3e} (iteration {iteration})"));
        }
        ui.label(format!("elapsed {:.0} s", r.started.elapsed().as_secs_f64()));
        ui.label(r.gpu.info.name.to_string());
        ui.separator();
        let mut integrator = s.integrator;
        egui::ComboBox::from_label("integrator").selected_text(integrator.to_string()).show_ui(ui, |ui| {
            for i in [Integrator::Pt, Integrator::Lt, Integrator::Bdpt, Integrator::Vcm, Integrator::Ppm] {
                ui.selectable_value(&mut integrator, i, i.to_string());
            }
        });
        actions.push(Action::Integrator(integrator));
        let mut depth = s.max_depth;
        ui.add(egui::Slider::new(&mut depth, 1..=64).text("max depth"));
        actions.push(Action::MaxDepth(depth));
        let mut mis = s.mis;
        egui::ComboBox::from_label("MIS").selected_text(mis.to_string()).show_ui(ui, |ui| {
            for m in [MisHeuristic::Balance, MisHeuristic::Power] {
                ui.selectable_value(&mut mis, m, m.to_string());
            }
        });
        actions.push(Action::Mis(mis));
        let mut scale = s.resolution_scale;
        ui.add(egui::Slider::new(&mut scale, 0.25..=2.0).text("resolution"));
        actions.push(Action::ResolutionScale(scale));
        ui.separator();
        let mut exposure = s.exposure;
        ui.add(egui::Slider::new(&mut exposure, -6.0..=6.0).text("exposure"));
        actions.push(Action::Exposure(exposure));
        let n = h[0].strategy_count() as usize;
        if n > 0 {
            let mut st = s.strategy;
            let name = |v: Option<(usize, bool)>| match v {
                None => "combined".to_string(),
                Some((image, w)) => {
                    let st = strategy_of(image as u32 / 2, 2);
                    format!("{}s={} t={} {}", if st.merge { "merge " } else { "" }, st.s, st.t, if w { "weighted" } else { "unweighted" })
                }
            };
            egui::ComboBox::from_label("strategy").selected_text(name(st)).show_ui(ui, |ui| {
                ui.selectable_value(&mut st, None, name(None));
                for k in 0..n {
                    for w in [true, false] {
                        let v = Some((2 * k + !w as usize, w));
                        ui.selectable_value(&mut st, v, name(v));
                    }
                }
            });
            actions.push(Action::Strategy(st));
        }
        let mut paused = s.paused;
        ui.checkbox(&mut paused, "pause");
        actions.push(Action::Pause(paused));
        if ui.button("save EXR + PNG").clicked() {
            *save = true;
        }
        if !r.message.is_empty() {
            ui.label(&r.message);
        }
        ui.separator();
        ui.label(if reference.is_some() { "relMSE: two-half estimate (blue), vs reference (orange)" } else { "relMSE: two-half estimate" });
        plot(ui, s);
        ui.label("drag: orbit · right-drag: pan · wheel: zoom · WASD/QE: fly");
    });
}

fn plot(ui: &mut egui::Ui, s: &ViewerState) {
    let (resp, painter) = ui.allocate_painter(egui::vec2(270.0, 180.0), egui::Sense::hover());
    let rect = resp.rect;
    painter.rect_filled(rect, 2.0, egui::Color32::from_gray(25));
    let Some(((t0, t1), (e0, e1))) = s.plot.bounds() else { return };
    let at = |t: f64, e: f64| {
        egui::pos2(
            rect.left() + ((t.log10() - t0) / (t1 - t0)) as f32 * rect.width(),
            rect.bottom() - ((e.log10() - e0) / (e1 - e0)) as f32 * rect.height(),
        )
    };
    for d in t0 as i32..=t1 as i32 {
        let x = at(10f64.powi(d), 10f64.powf(e0)).x;
        painter.line_segment([egui::pos2(x, rect.top()), egui::pos2(x, rect.bottom())], egui::Stroke::new(1.0, egui::Color32::from_gray(60)));
    }
    for d in e0 as i32..=e1 as i32 {
        let y = at(10f64.powf(t0), 10f64.powi(d)).y;
        painter.line_segment([egui::pos2(rect.left(), y), egui::pos2(rect.right(), y)], egui::Stroke::new(1.0, egui::Color32::from_gray(60)));
    }
    let est: Vec<egui::Pos2> = s.plot.points.iter().map(|(t, e, _)| at(*t, *e)).collect();
    painter.add(egui::Shape::line(est, egui::Stroke::new(2.0, egui::Color32::from_rgb(80, 150, 240))));
    let refd: Vec<egui::Pos2> = s.plot.points.iter().filter_map(|(t, _, r)| r.map(|r| at(*t, r))).collect();
    painter.add(egui::Shape::line(refd, egui::Stroke::new(2.0, egui::Color32::from_rgb(240, 150, 60))));
    painter.text(rect.left_top() + egui::vec2(4.0, 2.0), egui::Align2::LEFT_TOP, format!("1e{e1}"), egui::FontId::monospace(10.0), egui::Color32::GRAY);
    painter.text(rect.left_bottom() + egui::vec2(4.0, -2.0), egui::Align2::LEFT_BOTTOM, format!("1e{e0} · t 1e{t0}..1e{t1} s"), egui::FontId::monospace(10.0), egui::Color32::GRAY);
}

fn ui_image(ui: &mut egui::Ui, aspect: f32, texture: egui::TextureId, actions: &mut Vec<Action>) {
    egui::CentralPanel::default().show(ui, |ui| {
        let avail = ui.available_size();
        let size = if avail.x / avail.y > aspect { egui::vec2(avail.y * aspect, avail.y) } else { egui::vec2(avail.x, avail.x / aspect) };
        let resp = ui.add(egui::Image::new(egui::load::SizedTexture::new(texture, size)).sense(egui::Sense::click_and_drag()));
        let d = resp.drag_delta();
        if d != egui::Vec2::ZERO {
            if resp.dragged_by(egui::PointerButton::Primary) {
                actions.push(Action::Orbit(d.x * 0.01, d.y * 0.01));
            } else {
                actions.push(Action::Pan(d.x / size.x, d.y / size.y));
            }
        }
        if resp.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                actions.push(Action::Zoom((-scroll * 0.002).exp()));
            }
        }
        let step = ui.input(|i| {
            let k = |key| if i.key_down(key) { 1.0 } else { 0.0 };
            Vec3::new(k(egui::Key::D) - k(egui::Key::A), k(egui::Key::E) - k(egui::Key::Q), k(egui::Key::W) - k(egui::Key::S)) * 0.02
        });
        if step != Vec3::ZERO && !ui.ctx().egui_wants_keyboard_input() {
            actions.push(Action::Fly(step));
        }
    });
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_none() {
            if let Err(e) = self.start(event_loop) {
                self.fail(event_loop, e);
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(r) = self.running.as_mut() else { return };
        let response = r.egui_state.on_window_event(&r.window, &event);
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                r.config.width = size.width.max(1);
                r.config.height = size.height.max(1);
                r.surface.configure(&r.gpu.device, &r.config);
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.frame(event_loop) {
                    self.fail(event_loop, e);
                }
            }
            _ => {
                if response.repaint {
                    r.window.request_redraw();
                }
            }
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(r) = &self.running {
            r.window.request_redraw();
        }
    }
}
