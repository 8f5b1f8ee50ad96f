//! `render --tev HOST:PORT` speaks tev's TCP protocol: a tiny listener on loopback receives a
//! CreateImage packet (name, size, channels R, G, B), then UpdateImage v3 packets whose tiles
//! cover the image, the last of which hold exactly the image the render writes.

use duality::film::exr_io::read_exr_file;
use std::io::Read;
use std::net::TcpListener;
use std::process::Command;

fn u32_at(b: &[u8], i: usize) -> u32 {
    u32::from_le_bytes(b[i..i + 4].try_into().unwrap())
}

/// A packet body reader: strings end in 0, ints little endian.
struct Reader<'a>(&'a [u8], usize);

impl Reader<'_> {
    fn u8(&mut self) -> u8 {
        self.1 += 1;
        self.0[self.1 - 1]
    }
    fn i32(&mut self) -> i32 {
        self.1 += 4;
        i32::from_le_bytes(self.0[self.1 - 4..self.1].try_into().unwrap())
    }
    fn i64(&mut self) -> i64 {
        self.1 += 8;
        i64::from_le_bytes(self.0[self.1 - 8..self.1].try_into().unwrap())
    }
    fn string(&mut self) -> String {
        let end = self.1 + self.0[self.1..].iter().position(|&b| b == 0).expect("a 0-terminated string");
        let s = String::from_utf8(self.0[self.1..end].to_vec()).unwrap();
        self.1 = end + 1;
        s
    }
    fn f32(&mut self) -> f32 {
        self.1 += 4;
        f32::from_le_bytes(self.0[self.1 - 4..self.1].try_into().unwrap())
    }
}

#[test]
fn render_streams_to_tev() {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    let server = std::thread::spawn(move || {
        let (mut s, _) = listener.accept().unwrap();
        s.set_read_timeout(Some(std::time::Duration::from_secs(120))).unwrap();
        let mut all = Vec::new();
        s.read_to_end(&mut all).unwrap();
        all
    });
    let dir = std::env::temp_dir().join(format!("duality-tev-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("streamed.exr");
    let (w, h) = (20u32, 70u32); // taller than one 64-row tile
    let r = Command::new(env!("CARGO_BIN_EXE_duality"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["render", "scenes/cornell-box/cornell-box.gltf", "-o", out.to_str().unwrap(), "--width", &w.to_string(), "--height", &h.to_string(), "--spp", "8"])
        .args(["--tev", &format!("127.0.0.1:{port}")])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let bytes = server.join().unwrap();
    // Split into packets by their length fields.
    let mut packets = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let n = u32_at(&bytes, i) as usize;
        assert!(n >= 5 && i + n <= bytes.len(), "bad packet length {n} at {i}");
        packets.push(&bytes[i..i + n]);
        i += n;
    }
    let mut first = Reader(packets[0], 4);
    assert_eq!(first.u8(), 4, "the first packet creates the image");
    first.u8();
    assert_eq!(first.string(), "streamed.exr");
    assert_eq!((first.i32(), first.i32()), (w as i32, h as i32));
    assert_eq!(first.i32(), 3);
    assert_eq!([first.string(), first.string(), first.string()], ["R", "G", "B"]);
    assert!(packets.len() >= 3, "no updates");
    // The last update of each tile: assemble the final image.
    let mut image = vec![f32::NAN; (w * h * 3) as usize];
    for p in &packets[1..] {
        let mut r = Reader(p, 4);
        assert_eq!(r.u8(), 6, "updates are UpdateImage v3");
        r.u8();
        assert_eq!(r.string(), "streamed.exr");
        assert_eq!(r.i32(), 3);
        let names = [r.string(), r.string(), r.string()];
        assert_eq!(names, ["R", "G", "B"]);
        let (x, y, tw, th) = (r.i32() as u32, r.i32() as u32, r.i32() as u32, r.i32() as u32);
        let offsets = [r.i64(), r.i64(), r.i64()];
        let strides = [r.i64(), r.i64(), r.i64()];
        assert_eq!(offsets, [0, 1, 2]);
        assert_eq!(strides, [3, 3, 3]);
        assert!(x + tw <= w && y + th <= h);
        assert_eq!(p.len() - r.1, (tw * th * 3 * 4) as usize, "payload size");
        for py in y..y + th {
            for px in x..x + tw {
                for c in 0..3 {
                    image[((py * w + px) * 3 + c) as usize] = r.f32();
                }
            }
        }
    }
    let exr = read_exr_file(&out).unwrap();
    let rgb = exr.rgb(&out).unwrap();
    for (k, p) in rgb.iter().enumerate() {
        for c in 0..3 {
            assert_eq!(image[k * 3 + c], p[c], "pixel {k} channel {c}: tev got {} but the file has {}", image[k * 3 + c], p[c]);
        }
    }
}

#[test]
fn missing_tev_is_a_warning() {
    // Port 1 on loopback: nothing listens there.
    let dir = std::env::temp_dir().join(format!("duality-notev-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("x.png");
    let r = Command::new(env!("CARGO_BIN_EXE_duality"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["render", "scenes/cornell-box/cornell-box.gltf", "-o", out.to_str().unwrap(), "--width", "8", "--height", "8", "--spp", "1", "--tev", "127.0.0.1:1"])
        .output()
        .unwrap();
    assert!(r.status.success());
    assert!(String::from_utf8_lossy(&r.stderr).contains("warning: cannot reach tev"));
    assert!(out.exists());
}
