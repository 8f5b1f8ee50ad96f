//! glTF 2.0 → [`Scene`], as `shared/scene-semantics.md` reads it.
//! Every accessor range is checked before it is read, so malformed files give an error, not a panic.

use super::accessor;
use super::{AlphaMode, Camera, DirectionalLight, Material, MaterialKind, PointLight, Scene, SceneError, SpotLight, TexRef, Triangle};
use glam::{DMat4, DVec3, Mat3, Mat4, Vec2, Vec3, Vec4};
use gltf::khr_lights_punctual::Kind as LightKind;
use std::collections::BTreeMap;
use std::path::Path;

pub fn load_gltf(path: &Path) -> Result<Scene, SceneError> {
    let p = path.to_path_buf();
    // Last line of defence: a panic inside the glTF crate becomes an error naming the file.
    match std::panic::catch_unwind(|| load_inner(&p)) {
        Ok(r) => r,
        Err(_) => Err(SceneError::invalid(path, "malformed glTF (the reader failed)")),
    }
}

fn load_inner(path: &Path) -> Result<Scene, SceneError> {
    let err = |m: String| SceneError::invalid(path, m);
    if !path.exists() {
        return Err(err("no such file".into()));
    }
    let gltf = open_gltf(path).map_err(|e| err(format!("cannot read glTF: {e}")))?;
    let base = path.parent().unwrap_or(Path::new("."));
    for b in gltf.document.buffers() {
        if let gltf::buffer::Source::Uri(uri) = b.source() {
            if !uri.starts_with("data:") {
                let file = base.join(uri);
                if !file.is_file() {
                    return Err(err(format!("buffer {} refers to '{}', which does not exist", b.index(), file.display())));
                }
                let len = std::fs::metadata(&file).map(|m| m.len()).unwrap_or(0);
                if len < b.length() as u64 {
                    return Err(err(format!(
                        "buffer {} ('{}') has {len} bytes, the file says byteLength {} (truncated?)",
                        b.index(),
                        file.display(),
                        b.length()
                    )));
                }
            }
        }
    }
    let buffers = gltf::import_buffers(&gltf.document, Some(base), gltf.blob.clone())
        .map_err(|e| err(format!("cannot load buffer: {e}")))?;
    let doc = &gltf.document;
    let mut warnings = Warnings::default();

    let mut textures = TextureTable::default();
    let materials = load_materials(doc, &mut warnings, &mut textures);
    let scene_textures = textures.load(path, doc, base, &buffers)?;
    let default_material = materials.len() as u32; // glTF's default material, appended below
    let mut scene = Scene {
        path: path.to_path_buf(),
        triangles: Vec::new(),
        materials,
        textures: scene_textures,
        point_lights: Vec::new(),
        directional_lights: Vec::new(),
        spot_lights: Vec::new(),
        cameras: Vec::new(),
        background: Vec3::ZERO,
        environment: None,
        warnings: Vec::new(),
    };
    let mut used_default = false;
    let mut dropped = 0usize;

    let gscene = doc.default_scene().or_else(|| doc.scenes().next());
    let mut camera_nodes: Vec<(usize, Camera)> = Vec::new();
    if let Some(gscene) = gscene {
        read_scene_extras(path, &gscene, &mut scene, &mut warnings)?;
        // World space is re-centred on the scene's bounds (composed in f64): radiance does not
        // depend on where the scene is, but f32 precision does, so a scene kilometres from the
        // origin keeps the precision of one at the origin.
        let origin = scene_origin(&gscene);
        let recentre = DMat4::from_translation(-origin);
        let mut stack: Vec<(gltf::Node, DMat4)> = gscene.nodes().map(|n| (n, DMat4::IDENTITY)).collect();
        let mut guard = 0usize;
        while let Some((node, parent)) = stack.pop() {
            guard += 1;
            if guard > 10_000_000 {
                return Err(err("node hierarchy has a cycle".into()));
            }
            let world_d = parent * node_matrix(&node);
            let world = (recentre * world_d).as_mat4();
            if !world.is_finite() {
                return Err(err(format!("node {} has a non-finite transform", node.index())));
            }
            if node.skin().is_some() {
                warnings.add("skins (rendered in the static pose)");
            }
            if node.weights().is_some() {
                warnings.add("morph target weights (ignored)");
            }
            if let Some(mesh) = node.mesh() {
                for prim in mesh.primitives() {
                    if prim.mode() != gltf::mesh::Mode::Triangles {
                        warnings.add(&format!("primitive mode {:?} (skipped)", prim.mode()));
                        continue;
                    }
                    if prim.morph_targets().next().is_some() {
                        warnings.add("morph targets (ignored)");
                    }
                    let mat = match prim.material().index() {
                        Some(i) => i as u32,
                        None => {
                            used_default = true;
                            default_material
                        }
                    };
                    check_precision(&prim, &mesh, recentre * world_d).map_err(err)?;
                    let normal_map_set = scene.materials.get(mat as usize).and_then(|m| m.normal_texture).map(|t| t.uv_set);
                    dropped += read_primitive(path, &prim, &buffers, world, mat, normal_map_set, &mut scene.triangles)?;
                }
            }
            if let Some(cam) = node.camera() {
                match cam.projection() {
                    gltf::camera::Projection::Perspective(p) => {
                        let yfov = p.yfov();
                        if !(yfov > 0.0 && yfov < std::f32::consts::PI) {
                            return Err(err(format!("camera {} has yfov {yfov} outside (0, π)", cam.index())));
                        }
                        let name = cam.name().or(node.name()).map(str::to_string);
                        let mut c = Camera::from_world(name, world, yfov);
                        read_lens(path, &cam, &mut c)?;
                        camera_nodes.push((node.index(), c));
                    }
                    gltf::camera::Projection::Orthographic(_) => {
                        warnings.add("orthographic cameras (skipped)");
                    }
                }
            }
            if let Some(light) = node.light() {
                let colour = Vec3::from(light.color()) * light.intensity();
                if light.range().is_some() {
                    warnings.add("light range (ignored, no cut-off)");
                }
                match light.kind() {
                    LightKind::Point => {
                        scene.point_lights.push(PointLight { position: world.transform_point3(Vec3::ZERO), intensity: colour })
                    }
                    LightKind::Directional => {
                        let direction = world.transform_vector3(-Vec3::Z).normalize_or_zero();
                        if direction == Vec3::ZERO {
                            return Err(err(format!("directional light of node {} has a degenerate direction", node.index())));
                        }
                        scene.directional_lights.push(DirectionalLight { direction, irradiance: colour })
                    }
                    LightKind::Spot { inner_cone_angle, outer_cone_angle } => {
                        let direction = world.transform_vector3(-Vec3::Z).normalize_or_zero();
                        if direction == Vec3::ZERO {
                            return Err(err(format!("spot light of node {} has a degenerate direction", node.index())));
                        }
                        let outer = outer_cone_angle.clamp(1e-4, std::f32::consts::FRAC_PI_2);
                        scene.spot_lights.push(SpotLight {
                            position: world.transform_point3(Vec3::ZERO),
                            direction,
                            intensity: colour,
                            inner_cone: inner_cone_angle.clamp(0.0, outer),
                            outer_cone: outer,
                        })
                    }
                }
            }
            for child in node.children() {
                stack.push((child, world_d));
            }
        }
    }
    // First camera node in the order of glTF's `nodes` array.
    camera_nodes.sort_by_key(|(i, _)| *i);
    scene.cameras = camera_nodes.into_iter().map(|(_, c)| c).collect();
    if doc.animations().next().is_some() {
        warnings.add("animations (rendered in the static pose)");
    }
    if used_default {
        // glTF's default material is metallic 1, roughness 1 (a rough white metal).
        // glTF's default material: metallic 1, roughness 1, baseColor 1 (a rough white metal).
        scene.materials.push(Material::metal("default", Vec3::ONE, 1.0));
    }
    if dropped > 0 {
        warnings.add(&format!("{dropped} degenerate triangles (dropped)"));
    }
    if scene.materials.is_empty() {
        scene.materials.push(Material::lambertian("default", Vec3::ONE));
    }
    scene.warnings = warnings.finish();
    scene.apply_no_light_rule();
    Ok(scene)
}

/// Extensions the `gltf` crate's validation does not know but this loader implements.
const IMPLEMENTED_REQUIRED: &[&str] = &["KHR_mesh_quantization"];

/// The file, validated, with KHR_mesh_quantization accepted in `extensionsRequired` (this
/// loader decodes quantized attributes itself, src/scene/accessor.rs).
fn open_gltf(path: &Path) -> Result<gltf::Gltf, gltf::Error> {
    let bytes = std::fs::read(path).map_err(gltf::Error::Io)?;
    let g = gltf::Gltf::from_slice_without_validation(&bytes)?;
    let mut json = g.document.into_json();
    json.extensions_required.retain(|e| !IMPLEMENTED_REQUIRED.contains(&e.as_str()));
    Ok(gltf::Gltf { document: gltf::Document::from_json(json)?, blob: g.blob })
}

/// Warnings counted per feature, so a large scene prints each once.
#[derive(Default)]
struct Warnings(BTreeMap<String, usize>);

impl Warnings {
    fn add(&mut self, what: &str) {
        *self.0.entry(what.to_string()).or_default() += 1;
    }
    fn finish(self) -> Vec<String> {
        self.0.into_iter().map(|(k, n)| if n > 1 { format!("{k} (×{n})") } else { k }).collect()
    }
}

/// Textures referenced by materials, each (glTF texture, sRGB?) once.
#[derive(Default)]
struct TextureTable {
    refs: Vec<(usize, bool)>,
}

impl TextureTable {
    /// The texture's slot, with its uv set and KHR_texture_transform (whose own texCoord
    /// overrides the reference's).
    fn add(&mut self, info: &gltf::texture::Info, srgb: bool, w: &mut Warnings, what: &str) -> Option<TexRef> {
        let (offset, rotation, scale, set) = match info.texture_transform() {
            Some(t) => (t.offset(), t.rotation(), t.scale(), t.tex_coord()),
            None => ([0.0; 2], 0.0, [1.0; 2], None),
        };
        self.reference(info.texture().index(), set.unwrap_or(info.tex_coord()), offset, rotation, scale, srgb, w, what)
    }

    /// A normal texture's reference: its transform is in the extension map (`extensions`).
    fn add_normal(&mut self, n: &gltf::material::NormalTexture, w: &mut Warnings) -> Option<TexRef> {
        let t = n.extensions().and_then(|e| e.get("KHR_texture_transform"));
        let f2 = |k: &str, d: [f32; 2]| -> [f32; 2] {
            t.and_then(|t| t.get(k)).and_then(|v| v.as_array()).filter(|a| a.len() == 2).map(|a| [a[0].as_f64().unwrap_or(d[0] as f64) as f32, a[1].as_f64().unwrap_or(d[1] as f64) as f32]).unwrap_or(d)
        };
        let rotation = t.and_then(|t| t.get("rotation")).and_then(|v| v.as_f64()).unwrap_or(0.0) as f32;
        let set = t.and_then(|t| t.get("texCoord")).and_then(|v| v.as_u64()).map(|v| v as u32).unwrap_or(n.tex_coord());
        self.reference(n.texture().index(), set, f2("offset", [0.0; 2]), rotation, f2("scale", [1.0; 2]), false, w, "normalTexture")
    }

    #[allow(clippy::too_many_arguments)]
    fn reference(&mut self, texture: usize, set: u32, offset: [f32; 2], rotation: f32, scale: [f32; 2], srgb: bool, w: &mut Warnings, what: &str) -> Option<TexRef> {
        let set = if set > 1 {
            w.add(&format!("{what} uses TEXCOORD_{set} (only TEXCOORD_0 and _1 are read; TEXCOORD_0 used)"));
            0
        } else {
            set
        };
        let key = (texture, srgb);
        let i = self.refs.iter().position(|k| *k == key).unwrap_or_else(|| {
            self.refs.push(key);
            self.refs.len() - 1
        });
        Some(TexRef::transformed(i as u32, set, offset, rotation, scale))
    }

    fn load(&self, path: &Path, doc: &gltf::Document, base: &Path, buffers: &[gltf::buffer::Data]) -> Result<Vec<super::Texture>, SceneError> {
        if self.refs.is_empty() {
            return Ok(Vec::new());
        }
        let images = gltf::import_images(doc, Some(base), buffers).map_err(|e| SceneError::invalid(path, format!("cannot load texture image: {e}")))?;
        self.refs
            .iter()
            .map(|&(t, srgb)| {
                let tex = doc.textures().nth(t).ok_or_else(|| SceneError::invalid(path, format!("texture {t} does not exist")))?;
                let img = images.get(tex.source().index()).ok_or_else(|| SceneError::invalid(path, format!("texture {t}: image missing")))?;
                super::texture::from_gltf(path, img, &tex.sampler(), srgb)
            })
            .collect()
    }
}

fn load_materials(doc: &gltf::Document, w: &mut Warnings, textures: &mut TextureTable) -> Vec<Material> {
    doc.materials()
        .map(|m| {
            let name = m.name().map(str::to_string).unwrap_or_else(|| format!("material {}", m.index().unwrap_or(0)));
            let pbr = m.pbr_metallic_roughness();
            let bc = pbr.base_color_factor();
            let base_color = Vec3::new(bc[0], bc[1], bc[2]).clamp(Vec3::ZERO, Vec3::ONE);
            let strength = m.emissive_strength().unwrap_or(1.0);
            let emission = (Vec3::from(m.emissive_factor()) * strength).max(Vec3::ZERO);
            let (specular, specular_color) = m
                .specular()
                .map(|s| (s.specular_factor(), Vec3::from(s.specular_color_factor())))
                .unwrap_or((1.0, Vec3::ONE));
            let metallic = pbr.metallic_factor().clamp(0.0, 1.0);
            let roughness = pbr.roughness_factor().clamp(0.0, 1.0);
            let ior = m.ior().unwrap_or(1.5);
            // Material extensions the gltf crate does not parse (clearcoat, sheen, anisotropy,
            // iridescence, ...): rendered without them, named in a warning (scene-semantics.md).
            let unsupported: Vec<String> = m.extensions().map(|e| e.keys().cloned().collect()).unwrap_or_default();
            let mut sigma = Vec3::ZERO;
            let transmission = m.transmission().map(|t| t.transmission_factor().clamp(0.0, 1.0)).unwrap_or(0.0);
            let kind = match m.transmission() {
                Some(t) if t.transmission_factor() > 0.0 => {

                    match m.volume() {
                        Some(v) if v.thickness_factor() > 0.0 => {
                            let c = Vec3::from(v.attenuation_color());
                            let d = v.attenuation_distance();
                            if d.is_finite() && d > 0.0 {
                                // σ = −ln(c) / d, capped so that black stays finite (exp(−σt) → 0).
                                sigma = Vec3::new(-c.x.max(1e-30).ln(), -c.y.max(1e-30).ln(), -c.z.max(1e-30).ln()) / d;
                                sigma = sigma.clamp(Vec3::ZERO, Vec3::splat(1e20));
                            }
                            MaterialKind::Dielectric
                        }
                        _ => MaterialKind::ThinDielectric,
                    }
                }
                _ if metallic == 0.0 && specular == 0.0 => MaterialKind::Lambertian,
                _ => MaterialKind::Pbr,
            };
            let base_color_texture = pbr.base_color_texture().and_then(|i| textures.add(&i, true, w, "baseColorTexture"));
            let metallic_roughness_texture =
                pbr.metallic_roughness_texture().and_then(|i| textures.add(&i, false, w, "metallicRoughnessTexture"));
            let emissive_texture = m.emissive_texture().and_then(|i| textures.add(&i, true, w, "emissiveTexture"));
            let normal_texture = m.normal_texture().and_then(|n| textures.add_normal(&n, w));
            let normal_scale = m.normal_texture().map(|n| n.scale()).unwrap_or(1.0);
            if m.occlusion_texture().is_some() {
                w.add("occlusionTexture (ignored: light transport computes occlusion)");
            }
            let alpha_mode = match m.alpha_mode() {
                gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
                gltf::material::AlphaMode::Mask => AlphaMode::Mask(m.alpha_cutoff().unwrap_or(0.5)),
                gltf::material::AlphaMode::Blend => AlphaMode::Blend,
            };
            for u in unsupported {
                w.add(&format!("{u} in material '{name}' (rendered without it)"));
            }
            if !(ior >= 1.0 && ior.is_finite()) {
                w.add(&format!("ior {ior} in material '{name}' (clamped to 1)"));
            }
            Material {
                name,
                kind,
                base_color,
                emission,
                double_sided: m.double_sided(),
                metallic,
                roughness,
                ior: if ior.is_finite() { ior.max(1.0) } else { 1.5 },
                specular: specular.clamp(0.0, 1.0),
                specular_color: specular_color.max(Vec3::ZERO),
                sigma,
                base_color_texture,
                metallic_roughness_texture,
                emissive_texture,
                normal_texture,
                normal_scale,
                alpha_mode,
                base_alpha: bc[3].clamp(0.0, 1.0),
                transmission: if transmission > 0.0 { transmission } else { 1.0 },
                transmission_texture: m.transmission().and_then(|t| t.transmission_texture()).and_then(|i| textures.add(&i, false, w, "transmissionTexture")),
            }
        })
        .collect()
}

fn read_scene_extras(path: &Path, s: &gltf::Scene, scene: &mut Scene, w: &mut Warnings) -> Result<(), SceneError> {
    let Some(raw) = s.extras() else { return Ok(()) };
    let v: serde_json::Value =
        serde_json::from_str(raw.get()).map_err(|e| SceneError::invalid(path, format!("scene extras: {e}")))?;
    if let Some(bg) = v.get("background") {
        let a = bg.as_array().filter(|a| a.len() == 3).and_then(|a| {
            let f: Vec<f32> = a.iter().filter_map(|x| x.as_f64().map(|x| x as f32)).collect();
            (f.len() == 3 && f.iter().all(|x| x.is_finite() && *x >= 0.0)).then(|| Vec3::new(f[0], f[1], f[2]))
        });
        scene.background =
            a.ok_or_else(|| SceneError::invalid(path, "scene extras: background must be an RGB array of 3 non-negative numbers"))?;
    }
    if let Some(env) = v.get("environment") {
        let uri = env
            .get("uri")
            .and_then(|u| u.as_str())
            .ok_or_else(|| SceneError::invalid(path, "scene extras: environment needs a \"uri\" string"))?;
        let strength = env.get("strength").map(|x| x.as_f64()).unwrap_or(Some(1.0));
        let strength = strength
            .filter(|x| x.is_finite() && *x >= 0.0)
            .ok_or_else(|| SceneError::invalid(path, "scene extras: environment strength must be a non-negative number"))? as f32;
        let file = path.parent().unwrap_or(Path::new(".")).join(uri);
        let img = image::open(&file)
            .map_err(|e| SceneError::invalid(path, format!("environment map '{}': {e}", file.display())))?
            .into_rgb32f();
        let (width, height) = img.dimensions();
        let texels: Vec<Vec3> = img.pixels().map(|p| Vec3::new(p[0], p[1], p[2]).max(Vec3::ZERO) * strength).collect();
        if texels.iter().any(|t| !t.is_finite()) {
            return Err(SceneError::invalid(path, format!("environment map '{}' has non-finite texels", file.display())));
        }
        scene.environment = Some(super::Environment { width, height, texels });
    }
    let _ = w;
    Ok(())
}

fn read_lens(path: &Path, cam: &gltf::Camera, c: &mut Camera) -> Result<(), SceneError> {
    let Some(raw) = cam.extras() else { return Ok(()) };
    let v: serde_json::Value =
        serde_json::from_str(raw.get()).map_err(|e| SceneError::invalid(path, format!("camera extras: {e}")))?;
    let num = |k: &str| v.get(k).and_then(|x| x.as_f64()).map(|x| x as f32);
    if let Some(r) = num("aperture_radius") {
        if !(r >= 0.0 && r.is_finite()) {
            return Err(SceneError::invalid(path, format!("camera {}: aperture_radius {r} must be ≥ 0", cam.index())));
        }
        c.aperture_radius = r;
    }
    if let Some(d) = num("focus_distance") {
        if !(d > 0.0 && d.is_finite()) {
            return Err(SceneError::invalid(path, format!("camera {}: focus_distance {d} must be > 0", cam.index())));
        }
        c.focus_distance = d;
    }
    Ok(())
}

/// Appends the primitive's triangles in world space; returns how many degenerate ones it dropped.
/// `normal_map_set`: the uv set of the material's normal map, whose tangents the triangles then
/// carry (the file's TANGENT, else MikkTSpace from positions, normals and that set).
#[allow(clippy::too_many_arguments)]
fn read_primitive(
    path: &Path,
    prim: &gltf::Primitive,
    buffers: &[gltf::buffer::Data],
    world: Mat4,
    material: u32,
    normal_map_set: Option<u32>,
    out: &mut Vec<Triangle>,
) -> Result<usize, SceneError> {
    let err = |m: String| SceneError::invalid(path, m);
    let pos_acc = prim.get(&gltf::Semantic::Positions).ok_or_else(|| err("primitive without POSITION".into()))?;
    let positions: Vec<Vec3> = accessor::read_vec::<3>(path, &pos_acc, buffers, "POSITION")?.into_iter().map(Vec3::from).collect();
    let attribute = |sem: gltf::Semantic, what: &str| -> Result<Option<Vec<Vec<f32>>>, SceneError> {
        let Some(a) = prim.get(&sem) else { return Ok(None) };
        let (v, n) = accessor::read(path, &a, buffers, what)?;
        if v.len() / n.max(1) != positions.len() {
            return Err(err(format!("{what} has {} elements, POSITION {}", v.len() / n.max(1), positions.len())));
        }
        Ok(Some(v.chunks_exact(n).map(|c| c.iter().map(|&x| x as f32).collect()).collect()))
    };
    let vec3 = |v: &[f32]| Vec3::new(v[0], v.get(1).copied().unwrap_or(0.0), v.get(2).copied().unwrap_or(0.0));
    let normals: Option<Vec<Vec3>> = attribute(gltf::Semantic::Normals, "NORMAL")?.map(|v| v.iter().map(|c| vec3(c)).collect());
    let uv_set = |k: u32| -> Result<Option<Vec<Vec2>>, SceneError> {
        Ok(attribute(gltf::Semantic::TexCoords(k), &format!("TEXCOORD_{k}"))?.map(|v| v.iter().map(|c| Vec2::new(c[0], c.get(1).copied().unwrap_or(0.0))).collect()))
    };
    let uvs = uv_set(0)?;
    let uvs1 = uv_set(1)?;
    let file_tangents: Option<Vec<Vec4>> = attribute(gltf::Semantic::Tangents, "TANGENT")?
        .map(|v| v.iter().map(|c| Vec4::new(c[0], c[1], c[2], if c.get(3).copied().unwrap_or(1.0) < 0.0 { -1.0 } else { 1.0 })).collect());
    let indices: Vec<u32> = match prim.indices() {
        Some(a) => accessor::read_indices(path, &a, buffers)?,
        None => (0..positions.len() as u32).collect(),
    };
    if let Some(&bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
        return Err(err(format!(
            "index {bad} is out of range: the primitive has {} vertices (mesh accessor {})",
            positions.len(),
            prim.indices().map(|a| a.index()).unwrap_or(0)
        )));
    }
    if indices.len() % 3 != 0 {
        return Err(err(format!("{} indices is not a multiple of 3", indices.len())));
    }
    // Tangents in the primitive's own space, per corner (MikkTSpace's are per face corner).
    let corner_tangents: Option<Vec<Vec4>> = match normal_map_set {
        None => None,
        Some(_) if file_tangents.is_some() => file_tangents.as_ref().map(|t| indices.iter().map(|&i| t[i as usize]).collect()),
        Some(set) => {
            let uv = if set == 1 { uvs1.as_ref() } else { uvs.as_ref() };
            match (normals.as_ref(), uv) {
                (Some(n), Some(uv)) => Some(super::tangents::mikktspace(&positions, n, uv, &indices)),
                _ => None, // no normals or no uv: the normal map has no frame and is not applied
            }
        }
    };
    let flip = world.determinant() < 0.0;
    let normal_matrix = Mat3::from_mat4(world).inverse().transpose();
    let tangent_matrix = Mat3::from_mat4(world);
    let mut dropped = 0;
    for (f, tri) in indices.chunks_exact(3).enumerate() {
        let mut corner = [0usize, 1, 2];
        if flip {
            corner.swap(1, 2); // glTF: a negative determinant reverses the winding
        }
        let idx = corner.map(|c| tri[c] as usize);
        let p = idx.map(|i| world.transform_point3(positions[i]));
        let n = normals.as_ref().map(|n| idx.map(|i| (normal_matrix * n[i]).normalize_or_zero()));
        let uv = uvs.as_ref().map(|u| idx.map(|i| u[i]));
        let uv1 = uvs1.as_ref().map(|u| idx.map(|i| u[i]));
        // A mirrored instance mirrors the bitangent too: b = w · n × t stays consistent because
        // n and t both transform, and the determinant's sign flips the cross product.
        let w_sign = if flip { -1.0 } else { 1.0 };
        let tangent = corner_tangents.as_ref().map(|t| corner.map(|c| {
            let v = t[3 * f + c];
            (tangent_matrix * v.truncate()).normalize_or_zero().extend(v.w * w_sign)
        }));
        let t = Triangle { p, n, uv, material, uv1, tangent };
        let a = t.area();
        if !(a > 0.0 && a.is_finite()) || !p.iter().all(|q| q.is_finite()) {
            dropped += 1;
            continue;
        }
        // A zero or NaN shading normal falls back to the geometric one.
        let t = match t.n {
            Some(n) if n.iter().any(|v| !v.is_finite() || *v == Vec3::ZERO) => {
                let ng = t.geometric_normal();
                Triangle { n: Some(n.map(|v| if v.is_finite() && v != Vec3::ZERO { v } else { ng })), ..t }
            }
            _ => t,
        };
        out.push(t);
    }
    Ok(dropped)
}

/// Fewest f32 steps (ulps of its largest coordinate) a mesh may span: below it, rounding its
/// vertices to f32 moves them by more than 1/128 of its size, and the image would be wrong.
pub const MIN_ULPS_ACROSS: f64 = 64.0;

/// Where float32 runs out: a mesh so small for its distance from the scene's centre (after
/// re-centring) that f32 cannot hold its shape, e.g. a 1 mm box 10 km from the rest of a scene.
/// Checked in f64 on the accessor's bounds, before anything is rounded.
fn check_precision(prim: &gltf::Primitive, mesh: &gltf::Mesh, world: DMat4) -> Result<(), String> {
    let (lo, hi) = world_bounds(prim, world);
    let size = (hi - lo).length();
    let far = lo.abs().max(hi.abs()).max_element();
    let ulp = far * f32::EPSILON as f64;
    if size > 0.0 && size.is_finite() && size < MIN_ULPS_ACROSS * ulp {
        let name = mesh.name().map(|n| format!("'{n}'")).unwrap_or_else(|| format!("{}", mesh.index()));
        return Err(format!(
            "mesh {name} (primitive {}) is {size:.3e} m across but {far:.3e} m from the origin of the (re-centred) world, where float32 positions are {ulp:.2e} m apart: \
             its shape cannot be kept (it needs {MIN_ULPS_ACROSS} such steps across). Move it nearer the rest of the scene or render it in a scene of its own",
            prim.index()
        ));
    }
    Ok(())
}

/// World-space bounds (f64) of a primitive's POSITION bounds under `world`: its 8 corners.
fn world_bounds(prim: &gltf::Primitive, world: DMat4) -> (DVec3, DVec3) {
    let b = position_bounds(prim);
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for k in 0..8 {
        let c = DVec3::new(
            if k & 1 == 0 { b.min[0] } else { b.max[0] } as f64,
            if k & 2 == 0 { b.min[1] } else { b.max[1] } as f64,
            if k & 4 == 0 { b.min[2] } else { b.max[2] } as f64,
        );
        let w = world.transform_point3(c);
        lo = lo.min(w);
        hi = hi.max(w);
    }
    (lo, hi)
}

/// POSITION's min/max (glTF requires them), decoded like its values: a normalized integer
/// accessor (KHR_mesh_quantization) stores them in its component type.
fn position_bounds(prim: &gltf::Primitive) -> gltf::mesh::BoundingBox {
    let mut b = prim.bounding_box();
    if let Some(a) = prim.get(&gltf::Semantic::Positions).filter(|a| a.normalized()) {
        use gltf::accessor::DataType::*;
        let k = match a.data_type() {
            I8 => 127.0,
            U8 => 255.0,
            I16 => 32767.0,
            U16 => 65535.0,
            _ => 1.0,
        };
        let signed = matches!(a.data_type(), I8 | I16);
        b.min = b.min.map(|v| if signed { (v / k).max(-1.0) } else { v / k });
        b.max = b.max.map(|v| if signed { (v / k).max(-1.0) } else { v / k });
    }
    b
}

fn node_matrix(node: &gltf::Node) -> DMat4 {
    DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(|v| v as f64)))
}

/// Centre of the world-space bounds of every mesh's POSITION accessor (its min/max, which glTF
/// requires), with node transforms composed in f64, when it lies farther from the origin than
/// the bounds' diagonal (only then does f32 lose precision to the offset); else 0, so scenes near
/// the origin keep the coordinates their file gives.
fn scene_origin(gscene: &gltf::Scene) -> DVec3 {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    let mut stack: Vec<(gltf::Node, DMat4, usize)> = gscene.nodes().map(|n| (n, DMat4::IDENTITY, 0)).collect();
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > 1000 {
            continue; // a cycle: the main pass reports it
        }
        let world = parent * node_matrix(&node);
        if let Some(mesh) = node.mesh() {
            for prim in mesh.primitives() {
                let (a, b) = world_bounds(&prim, world);
                if a.is_finite() && b.is_finite() {
                    lo = lo.min(a);
                    hi = hi.max(b);
                }
            }
        }
        for child in node.children() {
            stack.push((child, world, depth + 1));
        }
    }
    let centre = 0.5 * (lo + hi);
    if lo.cmple(hi).all() && centre.length() > (hi - lo).length() {
        centre
    } else {
        DVec3::ZERO
    }
}
