use anyhow::{anyhow, Context, Result};
use std::sync::{Arc, Mutex};

/// Mesa's device-select Vulkan layer asks libwayland for a display when adapters are enumerated;
/// without XDG_RUNTIME_DIR libwayland prints "error: XDG_RUNTIME_DIR is invalid or not set" on
/// every device creation although nothing is wrong (no Wayland display can exist then). Before
/// the first Vulkan instance, an unset XDG_RUNTIME_DIR is pointed at the temporary directory,
/// where the probe simply finds no display. `Once` orders this before any Vulkan call of any
/// thread (every instance is made here), so no driver thread reads the environment meanwhile.
fn quiet_wayland_probe() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if std::env::var_os("XDG_RUNTIME_DIR").is_none_or(|v| v.is_empty()) && std::env::var_os("WAYLAND_DISPLAY").is_none() {
            std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
        }
    });
}

static FORCE_CHECKS: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Every device created from now on builds shaders with naga's runtime checks (`--shader-checks`).
pub fn force_shader_checks() {
    FORCE_CHECKS.store(true, std::sync::atomic::Ordering::Relaxed);
}

/// The adapter and device everything runs on. The adapter comes from the environment
/// (`WGPU_BACKEND`, `WGPU_ADAPTER_NAME`), else the primary backends' default; the device gets the
/// adapter's own limits (wgpu's defaults allow only 8 storage buffers per stage).
pub struct Gpu {
    /// Validation errors raised outside an error scope (wgpu's default would panic).
    pub errors: Arc<Mutex<Vec<String>>>,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    pub limits: wgpu::Limits,
    pub timestamps: bool,
    /// naga's runtime checks in the shaders built from now on (`gpu::shader::create_module`):
    /// off unless `DUALITY_SHADER_CHECKS=1` or `--shader-checks`.
    shader_checks: std::sync::atomic::AtomicBool,
}

impl Gpu {
    pub fn new() -> Result<Gpu> {
        Self::request(&Self::instance(), None)
    }

    /// Primary backends unless WGPU_BACKEND says otherwise (set but empty counts as unset): GL
    /// would add a second llvmpipe.
    pub fn instance() -> wgpu::Instance {
        quiet_wayland_probe();
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = wgpu::Backends::PRIMARY;
        let mut desc = desc.with_env();
        if std::env::var("WGPU_BACKEND").is_ok_and(|v| v.trim().is_empty()) {
            desc.backends = wgpu::Backends::PRIMARY;
        }
        wgpu::Instance::new(desc)
    }

    /// A device on an adapter that can present to `surface` (the viewer's window).
    pub fn for_surface(instance: &wgpu::Instance, surface: &wgpu::Surface) -> Result<Gpu> {
        Self::request(instance, Some(surface))
    }

    fn request(instance: &wgpu::Instance, surface: Option<&wgpu::Surface>) -> Result<Gpu> {
        let adapter = pollster::block_on(wgpu::util::initialize_adapter_from_env_or_default(instance, surface)).map_err(|e| {
            anyhow!(
                "no GPU adapter found ({e}). Duality needs a Vulkan driver; without a GPU install Mesa's \
                 lavapipe: apt-get install -y mesa-vulkan-drivers"
            )
        })?;
        let info = adapter.get_info();
        let limits = adapter.limits();
        let timestamps = adapter.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        let mut features = wgpu::Features::empty();
        if timestamps {
            features |= wgpu::Features::TIMESTAMP_QUERY;
        }
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("duality"),
            required_features: features,
            required_limits: limits.clone(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .with_context(|| format!("cannot create a device on adapter '{}'", info.name))?;
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut v) = sink.lock() {
                v.push(format!("{e:?}"));
            }
        }));
        let checks = FORCE_CHECKS.load(std::sync::atomic::Ordering::Relaxed)
            || std::env::var("DUALITY_SHADER_CHECKS").is_ok_and(|v| !v.is_empty() && v != "0");
        Ok(Gpu { errors, adapter, device, queue, info, limits, timestamps, shader_checks: checks.into() })
    }

    pub fn shader_checks(&self) -> bool {
        self.shader_checks.load(std::sync::atomic::Ordering::Relaxed)
    }

    pub fn set_shader_checks(&self, on: bool) {
        self.shader_checks.store(on, std::sync::atomic::Ordering::Relaxed);
    }

    pub fn describe(&self) -> String {
        format!("{} ({:?}, {:?}, driver {} {})", self.info.name, self.info.backend, self.info.device_type, self.info.driver, self.info.driver_info)
    }

    /// The first GPU error raised since the last call, if any.
    pub fn take_error(errors: &Mutex<Vec<String>>) -> Result<()> {
        let mut v = errors.lock().map_err(|_| anyhow!("GPU error log poisoned"))?;
        let first = v.drain(..).next();
        match first {
            Some(e) => Err(anyhow!("GPU error: {e}")),
            None => Ok(()),
        }
    }

    /// Runs `f` inside an error scope: validation errors become an `Err` instead of a panic.
    pub fn checked<T>(&self, what: &str, f: impl FnOnce() -> T) -> Result<T> {
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let out = f();
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(anyhow!("{what}: {e}"));
        }
        Ok(out)
    }
}
