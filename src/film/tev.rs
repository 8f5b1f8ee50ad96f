//! Streaming the image to a running tev (https://github.com/Tom94/tev) over its TCP protocol, as
//! pbrt-v4's `--display-server` does: a CreateImage packet, then UpdateImage (v3) packets with the
//! current mean per tile. Every packet is [u32 length, including itself][u8 type][payload], little
//! endian; strings end in a 0 byte, bools are one byte.

use anyhow::{Context, Result};
use glam::Vec3;
use std::io::Write;
use std::net::TcpStream;
use std::time::Duration;

const CREATE_IMAGE: u8 = 4;
const UPDATE_IMAGE_V3: u8 = 6;
/// Rows per UpdateImage packet (tev redraws per packet; keeps packets a few MB at most).
const TILE_ROWS: u32 = 64;

struct Packet(Vec<u8>);

impl Packet {
    fn new(kind: u8) -> Packet {
        let mut v = vec![0u8; 4];
        v.push(kind);
        Packet(v)
    }
    fn bool(mut self, b: bool) -> Self {
        self.0.push(b as u8);
        self
    }
    fn string(mut self, s: &str) -> Self {
        self.0.extend(s.bytes().filter(|&b| b != 0));
        self.0.push(0);
        self
    }
    fn i32(mut self, x: i32) -> Self {
        self.0.extend(x.to_le_bytes());
        self
    }
    fn i64(mut self, x: i64) -> Self {
        self.0.extend(x.to_le_bytes());
        self
    }
    fn f32s(mut self, xs: impl Iterator<Item = f32>) -> Self {
        for x in xs {
            self.0.extend(x.to_le_bytes());
        }
        self
    }
    fn finish(mut self) -> Vec<u8> {
        let n = self.0.len() as u32;
        self.0[..4].copy_from_slice(&n.to_le_bytes());
        self.0
    }
}

pub struct Tev {
    stream: TcpStream,
    name: String,
    width: u32,
    height: u32,
}

impl Tev {
    /// Connects and creates image `name` (channels R, G, B) in tev.
    pub fn connect(addr: &str, name: &str, width: u32, height: u32) -> Result<Tev> {
        let sock = std::net::ToSocketAddrs::to_socket_addrs(addr)
            .with_context(|| format!("--tev {addr}: not a host:port"))?
            .next()
            .with_context(|| format!("--tev {addr}: no address"))?;
        let stream = TcpStream::connect_timeout(&sock, Duration::from_secs(2)).with_context(|| format!("cannot reach tev at {addr} (is it running?)"))?;
        stream.set_nodelay(true).ok();
        let mut t = Tev { stream, name: name.to_string(), width, height };
        let mut p = Packet::new(CREATE_IMAGE).bool(true).string(name).i32(width as i32).i32(height as i32).i32(3);
        for c in ["R", "G", "B"] {
            p = p.string(c);
        }
        t.send(p.finish())?;
        Ok(t)
    }

    /// Sends the whole image (row 0 at the top), tile by tile.
    pub fn update(&mut self, pixels: &[Vec3]) -> Result<()> {
        let w = self.width;
        for y0 in (0..self.height).step_by(TILE_ROWS as usize) {
            let rows = TILE_ROWS.min(self.height - y0);
            let tile = &pixels[(y0 * w) as usize..((y0 + rows) * w) as usize];
            let mut p = Packet::new(UPDATE_IMAGE_V3).bool(false).string(&self.name).i32(3);
            for c in ["R", "G", "B"] {
                p = p.string(c);
            }
            // Interleaved RGB: channel c at offset c, stride 3.
            p = p.i32(0).i32(y0 as i32).i32(w as i32).i32(rows as i32).i64(0).i64(1).i64(2).i64(3).i64(3).i64(3);
            let p = p.f32s(tile.iter().flat_map(|v| v.to_array()));
            self.send(p.finish())?;
        }
        Ok(())
    }

    fn send(&mut self, bytes: Vec<u8>) -> Result<()> {
        self.stream.write_all(&bytes).context("sending to tev")
    }
}
