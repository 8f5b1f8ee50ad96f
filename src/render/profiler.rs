//! Per-stage GPU time from timestamp queries, written at the start and end of each stage's pass.

use std::collections::BTreeMap;

pub const MAX_QUERIES: u32 = 4096;

pub struct Profiler {
    pub query_set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    pub labels: Vec<&'static str>,
}

/// Accumulated GPU seconds per stage name.
#[derive(Clone, Debug, Default)]
pub struct StageTimes(pub BTreeMap<&'static str, f64>);

impl StageTimes {
    pub fn total(&self) -> f64 {
        self.0.values().sum()
    }
    pub fn add(&mut self, other: &StageTimes) {
        for (k, v) in &other.0 {
            *self.0.entry(k).or_default() += v;
        }
    }
}

impl Profiler {
    pub fn new(device: &wgpu::Device) -> Profiler {
        let query_set = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("stage timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: MAX_QUERIES,
        });
        let resolve = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamp resolve"),
            size: MAX_QUERIES as u64 * 8,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        Profiler { query_set, resolve, labels: Vec::new() }
    }

    /// Query indices for the next pass, or None once the set is full.
    pub fn next(&mut self, label: &'static str) -> Option<u32> {
        let k = self.labels.len() as u32;
        if 2 * k + 2 > MAX_QUERIES {
            return None;
        }
        self.labels.push(label);
        Some(2 * k)
    }

    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        let n = 2 * self.labels.len() as u32;
        if n > 0 {
            encoder.resolve_query_set(&self.query_set, 0..n, &self.resolve, 0);
        }
    }

    /// Reads the resolved timestamps (after the encoder's submission) and starts over.
    pub fn collect(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> anyhow::Result<StageTimes> {
        let n = 2 * self.labels.len();
        let mut out = StageTimes::default();
        if n == 0 {
            return Ok(out);
        }
        let ticks: Vec<u64> = crate::gpu::readback::read(device, queue, &self.resolve, n)?;
        let period = queue.get_timestamp_period() as f64 * 1e-9;
        for (i, label) in self.labels.iter().enumerate() {
            let dt = ticks[2 * i + 1].saturating_sub(ticks[2 * i]) as f64 * period;
            *out.0.entry(label).or_default() += dt;
        }
        self.labels.clear();
        Ok(out)
    }
}
