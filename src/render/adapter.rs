//! The adapter the explorer draws with, and the multisample anti-aliasing it can afford.
//!
//! Before the window opens, the adapter eframe will pick is probed with egui-wgpu's own
//! defaults (the same backends, `WGPU_BACKEND` and `WGPU_POWER_PREF` honoured): on a CPU
//! adapter (Mesa's lavapipe or llvmpipe) every MSAA sample is rasterised by the cores the
//! simulation runs on, so *auto* turns MSAA off there and uses 4× on a GPU, where it is
//! nearly free. 4× is the one count besides 1 that every wgpu adapter supports; 2× and 8×
//! are checked against the adapter's features for the window's colour formats. egui's own
//! anti-aliasing of shapes (feathering: a one-pixel blended rim around every line and
//! fill) is chosen the same way: off on a CPU adapter, where the rims of a dense plot
//! trace are most of what it rasterises, on a GPU; so are flat shapes (square corners,
//! no shadows: see `app::window::flatten`), on on a CPU adapter.

use egui_wgpu::wgpu;

/// Multisample anti-aliasing of the explorer window (`gearscope app --msaa`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Msaa {
    /// 1 (off) on a CPU adapter, 4 on a GPU.
    #[default]
    Auto,
    /// This many samples per pixel: 1, 2, 4 or 8.
    Samples(u32),
}

impl std::str::FromStr for Msaa {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "auto" => Ok(Self::Auto),
            t => match t.parse::<u32>() {
                Ok(n @ (1 | 2 | 4 | 8)) => Ok(Self::Samples(n)),
                _ => Err(format!(
                    "invalid MSAA `{s}`: expected auto, 1 (off), 2, 4 or 8"
                )),
            },
        }
    }
}

/// An auto/on/off choice whose *auto* follows the adapter: egui's feathering
/// (`gearscope app --feathering`, auto = on on a GPU) and flat shapes (`--flat-shapes`,
/// auto = on on a CPU adapter).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AdapterSwitch {
    /// What suits the adapter (see the option).
    #[default]
    Auto,
    /// On whatever the adapter.
    On,
    /// Off whatever the adapter.
    Off,
}

impl std::str::FromStr for AdapterSwitch {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "auto" => Ok(Self::Auto),
            "on" => Ok(Self::On),
            "off" => Ok(Self::Off),
            _ => Err(format!("invalid value `{s}`: expected auto, on or off")),
        }
    }
}

impl AdapterSwitch {
    /// Whether the switch is on, *auto* resolving to `auto_on`.
    pub fn resolve(self, auto_on: bool) -> bool {
        match self {
            Self::Auto => auto_on,
            Self::On => true,
            Self::Off => false,
        }
    }
}

/// The probed adapter and the sample count chosen for it.
#[derive(Debug, Clone, PartialEq)]
pub struct AdapterChoice {
    /// The adapter's name as wgpu reports it.
    pub name: String,
    /// Discrete, integrated or virtual GPU, or a CPU rasteriser.
    pub device_type: wgpu::DeviceType,
    /// The graphics API (Vulkan, GL, …).
    pub backend: wgpu::Backend,
    /// Samples per pixel of the window and the gear pass.
    pub msaa_samples: u32,
}

impl AdapterChoice {
    /// "CPU" or "GPU" (integrated, discrete, virtual or unknown), for the stats file.
    pub fn kind(&self) -> &'static str {
        if self.device_type == wgpu::DeviceType::Cpu {
            "CPU"
        } else {
            "GPU"
        }
    }
}

/// The sample count for `msaa` on an adapter of `device_type` supporting `supported`
/// counts; an explicit count the adapter lacks is an error naming the ones it has.
pub fn samples_for(
    msaa: Msaa,
    device_type: wgpu::DeviceType,
    supported: &[u32],
    adapter: &str,
) -> Result<u32, String> {
    match msaa {
        Msaa::Auto if device_type == wgpu::DeviceType::Cpu => Ok(1),
        Msaa::Auto => Ok(4),
        Msaa::Samples(n) if supported.contains(&n) => Ok(n),
        Msaa::Samples(n) => Err(format!(
            "--msaa {n}: the adapter `{adapter}` supports {supported:?} samples per pixel"
        )),
    }
}

/// Probes the adapter eframe will use and chooses its sample count.
pub fn choose(msaa: Msaa) -> Result<AdapterChoice, String> {
    let setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    let desc = &setup.instance_descriptor;
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: desc.backends,
        flags: desc.flags,
        backend_options: desc.backend_options.clone(),
        memory_budget_thresholds: desc.memory_budget_thresholds,
        display: None,
    });
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: setup.power_preference,
        ..Default::default()
    }))
    .map_err(|e| {
        format!("no wgpu adapter ({e}): install mesa-vulkan-drivers (scripts/setup.sh)")
    })?;
    let info = adapter.get_info();
    // The counts every usual window format supports (egui-wgpu picks one of them).
    let supported: Vec<u32> = [1, 2, 4, 8]
        .into_iter()
        .filter(|&n| {
            [
                wgpu::TextureFormat::Bgra8Unorm,
                wgpu::TextureFormat::Rgba8Unorm,
            ]
            .iter()
            .all(|&f| {
                adapter
                    .get_texture_format_features(f)
                    .flags
                    .sample_count_supported(n)
            })
        })
        .collect();
    Ok(AdapterChoice {
        msaa_samples: samples_for(msaa, info.device_type, &supported, &info.name)?,
        name: info.name,
        device_type: info.device_type,
        backend: info.backend,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_is_off_on_a_cpu_and_four_on_a_gpu_and_explicit_counts_are_checked() {
        let cpu = wgpu::DeviceType::Cpu;
        let gpu = wgpu::DeviceType::DiscreteGpu;
        let has = [1, 4];
        assert_eq!(samples_for(Msaa::Auto, cpu, &has, "llvmpipe"), Ok(1));
        assert_eq!(samples_for(Msaa::Auto, gpu, &has, "gpu"), Ok(4));
        assert_eq!(samples_for(Msaa::Samples(4), cpu, &has, "llvmpipe"), Ok(4));
        let e = samples_for(Msaa::Samples(8), cpu, &has, "llvmpipe").unwrap_err();
        assert!(e.contains("--msaa 8") && e.contains("[1, 4]"), "{e}");
        assert_eq!("auto".parse(), Ok(Msaa::Auto));
        assert_eq!("2".parse(), Ok(Msaa::Samples(2)));
        assert!(
            "3".parse::<Msaa>()
                .unwrap_err()
                .contains("auto, 1 (off), 2, 4 or 8")
        );
    }

    #[test]
    fn a_switch_is_what_it_says_or_what_auto_resolves_to() {
        assert!(AdapterSwitch::Auto.resolve(true));
        assert!(!AdapterSwitch::Auto.resolve(false));
        assert!(AdapterSwitch::On.resolve(false));
        assert!(!AdapterSwitch::Off.resolve(true));
        assert_eq!(" off".parse(), Ok(AdapterSwitch::Off));
        assert_eq!("on".parse(), Ok(AdapterSwitch::On));
        let e = "maybe".parse::<AdapterSwitch>().unwrap_err();
        assert!(
            e.contains("`maybe`") && e.contains("auto, on or off"),
            "{e}"
        );
    }

    #[test]
    fn the_software_adapter_is_found_and_drawn_without_msaa() {
        // The test machines have no GPU: Mesa's lavapipe (scripts/setup.sh) is the adapter.
        let Ok(c) = choose(Msaa::Auto) else {
            panic!("no adapter: run scripts/setup.sh (mesa-vulkan-drivers)");
        };
        if c.device_type == wgpu::DeviceType::Cpu {
            assert_eq!((c.msaa_samples, c.kind()), (1, "CPU"), "{c:?}");
        } else {
            assert_eq!((c.msaa_samples, c.kind()), (4, "GPU"), "{c:?}");
        }
    }
}
