//! EXR files with metadata and extra layers, through the `exr` crate (`image` writes neither):
//! one part, linear f32 channels, layers as channel groups (`albedo.R`, `normal.X`, `depth.Z`,
//! as pbrt-v4's and Mitsuba's AOV films and tev read them), and Duality's settings as text
//! attributes `duality:<key>` in the header.

use super::output::write_atomic;
use anyhow::{anyhow, bail, Context, Result};
use exr::prelude::*;
use glam::Vec3;
use std::collections::BTreeMap;
use std::path::Path;

/// One channel of a `width × height` image, row 0 at the top.
pub struct Channel {
    pub name: String,
    pub data: Vec<f32>,
}

/// The R, G, B channels of `pixels` under `prefix` (`""` for the main image, else `prefix.R` …).
pub fn rgb_channels(prefix: &str, pixels: &[Vec3], names: [&str; 3]) -> Vec<Channel> {
    (0..3)
        .map(|c| Channel {
            name: if prefix.is_empty() { names[c].to_string() } else { format!("{prefix}.{}", names[c]) },
            data: pixels.iter().map(|p| p[c]).collect(),
        })
        .collect()
}

/// Writes the channels and `meta` (key → text) atomically.
pub fn write_exr(path: &Path, width: u32, height: u32, channels: Vec<Channel>, meta: &BTreeMap<String, String>) -> Result<()> {
    let n = width as usize * height as usize;
    if let Some(c) = channels.iter().find(|c| c.data.len() != n) {
        bail!("internal: channel {} has {} values for a {width}×{height} image", c.name, c.data.len());
    }
    let list: SmallVec<[AnyChannel<FlatSamples>; 4]> = channels.into_iter().map(|c| AnyChannel::new(c.name.as_str(), FlatSamples::F32(c.data))).collect();
    let mut attributes = LayerAttributes::default();
    for (k, v) in meta {
        attributes.other.insert(Text::from(format!("duality:{k}").as_str()), AttributeValue::Text(Text::from(v.as_str())));
    }
    let layer = Layer::new((width as usize, height as usize), attributes, Encoding::FAST_LOSSLESS, AnyChannels::sort(list));
    let image = Image::from_layer(layer);
    let mut bytes = Vec::new();
    image.write().to_buffered(std::io::Cursor::new(&mut bytes)).map_err(|e| anyhow!("{}: encoding EXR: {e}", path.display()))?;
    write_atomic(path, &bytes)
}

/// An EXR read back: size, every channel by name, and Duality's metadata (`duality:` stripped).
pub struct ExrFile {
    pub width: u32,
    pub height: u32,
    pub channels: BTreeMap<String, Vec<f32>>,
    pub meta: BTreeMap<String, String>,
}

impl ExrFile {
    /// The main image (channels R, G, B).
    pub fn rgb(&self, path: &Path) -> Result<Vec<Vec3>> {
        let get = |c: &str| self.channels.get(c).with_context(|| format!("{}: no channel {c}", path.display()));
        let (r, g, b) = (get("R")?, get("G")?, get("B")?);
        Ok((0..r.len()).map(|i| Vec3::new(r[i], g[i], b[i])).collect())
    }
}

pub fn read_exr_file(path: &Path) -> Result<ExrFile> {
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .map_err(|e| anyhow!("{}: not a readable EXR: {e}", path.display()))?;
    let layer = &image.layer_data;
    let (w, h) = (layer.size.0 as u32, layer.size.1 as u32);
    let channels = layer.channel_data.list.iter().map(|c| (c.name.to_string(), c.sample_data.values_as_f32().collect())).collect();
    let mut meta = BTreeMap::new();
    for (k, v) in layer.attributes.other.iter().chain(image.attributes.other.iter()) {
        if let (Some(key), AttributeValue::Text(t)) = (k.to_string().strip_prefix("duality:").map(str::to_string), v) {
            meta.insert(key, t.to_string());
        }
    }
    Ok(ExrFile { width: w, height: h, channels, meta })
}
