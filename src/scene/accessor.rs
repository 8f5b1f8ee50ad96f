//! glTF accessors decoded to numbers: every component type, `normalized` integers
//! (KHR_mesh_quantization), byte strides and sparse substitution (glTF 2.0 §3.6.2.3,
//! §5.1.1), each range checked against its buffer view first.

use super::SceneError;
use std::path::Path;

/// Components per element of an accessor type.
fn components(d: gltf::accessor::Dimensions) -> usize {
    use gltf::accessor::Dimensions::*;
    match d {
        Scalar => 1,
        Vec2 => 2,
        Vec3 => 3,
        Vec4 => 4,
        Mat2 => 4,
        Mat3 => 9,
        Mat4 => 16,
    }
}

fn component_size(t: gltf::accessor::DataType) -> usize {
    use gltf::accessor::DataType::*;
    match t {
        I8 | U8 => 1,
        I16 | U16 => 2,
        U32 | F32 => 4,
    }
}

/// One component at `b`, as glTF defines its value: normalized integers map to [0, 1] or
/// [−1, 1] (signed: max(c / (2ⁿ⁻¹ − 1), −1)); others are their value.
fn component(b: &[u8], t: gltf::accessor::DataType, normalized: bool) -> f64 {
    use gltf::accessor::DataType::*;
    match t {
        I8 => {
            let c = b[0] as i8 as f64;
            if normalized { (c / 127.0).max(-1.0) } else { c }
        }
        U8 => {
            let c = b[0] as f64;
            if normalized { c / 255.0 } else { c }
        }
        I16 => {
            let c = i16::from_le_bytes([b[0], b[1]]) as f64;
            if normalized { (c / 32767.0).max(-1.0) } else { c }
        }
        U16 => {
            let c = u16::from_le_bytes([b[0], b[1]]) as f64;
            if normalized { c / 65535.0 } else { c }
        }
        U32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
        F32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
    }
}

/// The bytes of a buffer view, checked against its buffer.
fn view_bytes<'b>(view: &gltf::buffer::View, buffers: &'b [gltf::buffer::Data], err: &dyn Fn(String) -> SceneError) -> Result<&'b [u8], SceneError> {
    let buf = view.buffer();
    let data = buffers.get(buf.index()).ok_or_else(|| err(format!("buffer {} missing", buf.index())))?;
    let end = view.offset().checked_add(view.length()).ok_or_else(|| err("buffer view overflows".into()))?;
    if end > data.len() {
        return Err(err(format!(
            "buffer view {} (offset {} + length {}) overruns buffer {} of {} bytes",
            view.index(),
            view.offset(),
            view.length(),
            buf.index(),
            data.len()
        )));
    }
    Ok(&data[view.offset()..end])
}

/// `count` elements of `n` components of type `t` from `bytes` at `offset` with `stride`.
fn read_dense(bytes: &[u8], offset: usize, stride: usize, count: usize, n: usize, t: gltf::accessor::DataType, normalized: bool, what: &str, err: &dyn Fn(String) -> SceneError) -> Result<Vec<f64>, SceneError> {
    let cs = component_size(t);
    let elem = n * cs;
    if count > 0 {
        let need = offset + stride * (count - 1) + elem;
        if need > bytes.len() {
            return Err(err(format!("{count} {what} elements need {need} bytes, the buffer view has {}", bytes.len())));
        }
    }
    let mut out = Vec::with_capacity(count * n);
    for i in 0..count {
        let at = offset + i * stride;
        for c in 0..n {
            out.push(component(&bytes[at + c * cs..], t, normalized));
        }
    }
    Ok(out)
}

/// All elements of the accessor, `components` values each, flattened; sparse substitutions
/// applied. Errors name the accessor and what it was read for.
pub fn read(path: &Path, a: &gltf::Accessor, buffers: &[gltf::buffer::Data], what: &str) -> Result<(Vec<f64>, usize), SceneError> {
    let err = |m: String| SceneError::invalid(path, format!("accessor {} ({what}): {m}", a.index()));
    let n = components(a.dimensions());
    let t = a.data_type();
    let count = a.count();
    let mut values = match a.view() {
        Some(view) => {
            let bytes = view_bytes(&view, buffers, &err)?;
            let elem = n * component_size(t);
            let stride = view.stride().unwrap_or(elem);
            if stride < elem {
                return Err(err(format!("byteStride {stride} is smaller than an element ({elem} bytes)")));
            }
            read_dense(bytes, a.offset(), stride, count, n, t, a.normalized(), "accessor", &err)?
        }
        // No buffer view: all zeros until sparse values replace some (glTF §3.6.2.3).
        None if a.sparse().is_some() => vec![0.0; count * n],
        None => return Err(err("has no buffer view".into())),
    };
    if let Some(s) = a.sparse() {
        let k = s.count();
        let iv = s.indices().view();
        let ib = view_bytes(&iv, buffers, &err)?;
        let it = match s.indices().index_type() {
            gltf::accessor::sparse::IndexType::U8 => gltf::accessor::DataType::U8,
            gltf::accessor::sparse::IndexType::U16 => gltf::accessor::DataType::U16,
            gltf::accessor::sparse::IndexType::U32 => gltf::accessor::DataType::U32,
        };
        let idx = read_dense(ib, s.indices().offset(), component_size(it), k, 1, it, false, "sparse index", &err)?;
        let vv = s.values().view();
        let vb = view_bytes(&vv, buffers, &err)?;
        let vals = read_dense(vb, s.values().offset(), n * component_size(t), k, n, t, a.normalized(), "sparse value", &err)?;
        for (j, &i) in idx.iter().enumerate() {
            let i = i as usize;
            if i >= count {
                return Err(err(format!("sparse index {i} is out of range (count {count})")));
            }
            values[i * n..(i + 1) * n].copy_from_slice(&vals[j * n..(j + 1) * n]);
        }
    }
    Ok((values, n))
}

/// The accessor as `N`-component f32 vectors; refuses another component count.
pub fn read_vec<const N: usize>(path: &Path, a: &gltf::Accessor, buffers: &[gltf::buffer::Data], what: &str) -> Result<Vec<[f32; N]>, SceneError> {
    let (v, n) = read(path, a, buffers, what)?;
    if n != N {
        return Err(SceneError::invalid(path, format!("accessor {} ({what}): has {n} components per element, {N} expected", a.index())));
    }
    Ok(v.chunks_exact(N).map(|c| std::array::from_fn(|i| c[i] as f32)).collect())
}

/// A scalar accessor of integers (indices), exact up to u32.
pub fn read_indices(path: &Path, a: &gltf::Accessor, buffers: &[gltf::buffer::Data]) -> Result<Vec<u32>, SceneError> {
    use gltf::accessor::DataType::*;
    if !matches!(a.data_type(), U8 | U16 | U32) || a.dimensions() != gltf::accessor::Dimensions::Scalar {
        return Err(SceneError::invalid(path, format!("accessor {} (indices): must be unsigned integer scalars", a.index())));
    }
    let (v, _) = read(path, a, buffers, "indices")?;
    Ok(v.into_iter().map(|x| x as u32).collect())
}
