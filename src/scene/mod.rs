//! Scene description after loading: world-space triangles, materials, lights, cameras.
//! What each quantity means physically is fixed by `shared/scene-semantics.md`.

mod camera;
mod features;
mod accessor;
mod gltf_load;
pub mod tangents;
pub mod mesh;
pub mod texture;

pub use camera::Camera;
pub use features::Features;
pub use gltf_load::load_gltf;
pub use texture::Texture;

use glam::{Vec2, Vec3, Vec4};
use std::path::PathBuf;

/// Errors while reading a scene; each names the file and the problem.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("{path}: {message}")]
    Invalid { path: PathBuf, message: String },
    #[error("{path}: camera '{name}' not found (the scene has: {available})")]
    NoSuchCamera { path: PathBuf, name: String, available: String },
}

impl SceneError {
    pub fn invalid(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        SceneError::Invalid { path: path.into(), message: message.into() }
    }
}

/// Material models of scene-semantics.md (the GPU's `MAT_*` in shaders/bsdf.wgsl).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MaterialKind {
    /// metallic 0 and `KHR_materials_specular` factor 0: exactly Lambertian.
    Lambertian = 0,
    /// glTF's metal/dielectric mix: GGX specular (Schlick Fresnel) over a Lambertian base.
    Pbr = 1,
    /// `KHR_materials_transmission` + `KHR_materials_volume`: a solid, refracting dielectric.
    Dielectric = 2,
    /// Transmission without volume: a thin wall.
    ThinDielectric = 3,
}

#[derive(Clone, Debug)]
pub struct Material {
    pub name: String,
    pub kind: MaterialKind,
    /// Linear RGB `baseColorFactor`.
    pub base_color: Vec3,
    /// Radiance L_e (W·sr⁻¹·m⁻²), already multiplied by `KHR_materials_emissive_strength`.
    pub emission: Vec3,
    /// Emits from both faces (glTF `doubleSided`).
    pub double_sided: bool,
    pub metallic: f32,
    /// Perceptual roughness; GGX α = roughness².
    pub roughness: f32,
    /// `KHR_materials_ior` (default 1.5).
    pub ior: f32,
    /// `KHR_materials_specular` factor and colour (defaults 1 and white).
    pub specular: f32,
    pub specular_color: Vec3,
    /// Beer–Lambert σ per channel inside a solid dielectric (`KHR_materials_volume`).
    pub sigma: Vec3,
    /// Texture references: which texture, which uv set, which `KHR_texture_transform`.
    pub base_color_texture: Option<TexRef>,
    pub metallic_roughness_texture: Option<TexRef>,
    pub emissive_texture: Option<TexRef>,
    /// Tangent-space normal map and its `scale`.
    pub normal_texture: Option<TexRef>,
    pub normal_scale: f32,
    /// `alphaMode` with `baseColorFactor`.a (× the base colour texture's alpha).
    pub alpha_mode: AlphaMode,
    pub base_alpha: f32,
    /// `KHR_materials_transmission` factor of a dielectric kind (1: all glass; below 1 glTF's
    /// mix with the metal/dielectric base).
    pub transmission: f32,
    /// `transmissionTexture`: its R channel multiplies the factor.
    pub transmission_texture: Option<TexRef>,
}

/// glTF `alphaMode` (scene-semantics.md, "What real-world assets carry").
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AlphaMode {
    Opaque,
    /// Absent where alpha < cutoff, for every ray.
    Mask(f32),
    /// Met with probability alpha (stochastic coverage).
    Blend,
}

/// A material's use of a texture: the texture, the `TEXCOORD_n` set, and the
/// `KHR_texture_transform` as a 2×3 matrix on (u, v, 1): T · R · S, as the extension defines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexRef {
    pub texture: u32,
    pub uv_set: u32,
    pub transform: [[f32; 3]; 2],
}

impl TexRef {
    pub const IDENTITY: [[f32; 3]; 2] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

    /// Texture `texture` on TEXCOORD_0, untransformed.
    pub fn plain(texture: u32) -> TexRef {
        TexRef { texture, uv_set: 0, transform: Self::IDENTITY }
    }

    /// KHR_texture_transform: uv' = T(offset) · R(rotation) · S(scale) · uv, with
    /// R = [[cos, sin], [−sin, cos]] (the extension's matrix, rotating the image clockwise).
    pub fn transformed(texture: u32, uv_set: u32, offset: [f32; 2], rotation: f32, scale: [f32; 2]) -> TexRef {
        let (s, c) = rotation.sin_cos();
        TexRef {
            texture,
            uv_set,
            transform: [[c * scale[0], s * scale[1], offset[0]], [-s * scale[0], c * scale[1], offset[1]]],
        }
    }

    pub fn apply(&self, uv: Vec2) -> Vec2 {
        let m = self.transform;
        Vec2::new(m[0][0] * uv.x + m[0][1] * uv.y + m[0][2], m[1][0] * uv.x + m[1][1] * uv.y + m[1][2])
    }
}

/// Below this GGX α a lobe is a delta (shaders/bsdf.wgsl `DELTA_ALPHA`; tests/specialisation.rs
/// holds the two equal).
pub const DELTA_ALPHA: f32 = 1e-4;

impl Material {
    pub fn lambertian(name: &str, base_color: Vec3) -> Self {
        Material {
            name: name.to_string(),
            kind: MaterialKind::Lambertian,
            base_color,
            emission: Vec3::ZERO,
            double_sided: false,
            metallic: 0.0,
            roughness: 1.0,
            ior: 1.5,
            specular: 0.0,
            specular_color: Vec3::ONE,
            sigma: Vec3::ZERO,
            base_color_texture: None,
            metallic_roughness_texture: None,
            emissive_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            alpha_mode: AlphaMode::Opaque,
            base_alpha: 1.0,
            transmission: 1.0,
            transmission_texture: None,
        }
    }

    /// GGX conductor (metallic 1), F0 = baseColor.
    pub fn metal(name: &str, base_color: Vec3, roughness: f32) -> Self {
        Material { kind: MaterialKind::Pbr, metallic: 1.0, roughness, specular: 1.0, ..Material::lambertian(name, base_color) }
    }

    /// Opaque dielectric: GGX specular layer (ior 1.5) over a Lambertian base.
    pub fn plastic(name: &str, base_color: Vec3, roughness: f32) -> Self {
        Material { kind: MaterialKind::Pbr, roughness, specular: 1.0, ..Material::lambertian(name, base_color) }
    }

    pub fn glass(name: &str, ior: f32, roughness: f32, thin: bool) -> Self {
        Material {
            kind: if thin { MaterialKind::ThinDielectric } else { MaterialKind::Dielectric },
            roughness,
            ior,
            specular: 1.0,
            ..Material::lambertian(name, Vec3::ONE)
        }
    }
    pub fn emissive(mut self, emission: Vec3, double_sided: bool) -> Self {
        self.emission = emission;
        self.double_sided = double_sided;
        self
    }
    pub fn is_emissive(&self) -> bool {
        self.emission.max_element() > 0.0
    }

    /// Every texture slot (base colour, metallic-roughness, emissive, normal, transmission).
    pub fn texture_refs(&self) -> [Option<TexRef>; 5] {
        [self.base_color_texture, self.metallic_roughness_texture, self.emissive_texture, self.normal_texture, self.transmission_texture]
    }

    /// The glass's weight in glTF's transmission mix, W = t (1 − metallic) (1 for other kinds;
    /// shaders/bsdf.wgsl).
    pub fn glass_weight(&self) -> f32 {
        match self.kind {
            MaterialKind::Dielectric | MaterialKind::ThinDielectric => (self.transmission * (1.0 - self.metallic)).clamp(0.0, 1.0),
            _ => 1.0,
        }
    }

    pub fn is_dielectric(&self) -> bool {
        matches!(self.kind, MaterialKind::Dielectric | MaterialKind::ThinDielectric)
    }

    /// Whether GGX's α = roughness² can reach the shaders' DELTA_ALPHA (below it a lobe is a
    /// delta). A metallic-roughness texture only scales the factor down (its G channel in
    /// [0, 1]); the margin covers the shader's rounding of (√α · g)².
    pub fn may_be_rough(&self) -> bool {
        let alpha = self.roughness * self.roughness;
        let margin = if self.metallic_roughness_texture.is_some() { 0.99 } else { 1.0 };
        alpha >= DELTA_ALPHA * margin
    }

    /// Whether metallic can be below 1 (a diffuse base under the specular lobe); the texture's
    /// B channel only scales the factor down.
    pub fn may_be_nonmetal(&self) -> bool {
        self.metallic < 1.0 || self.metallic_roughness_texture.is_some()
    }

    /// Whether the BSDF is glTF's mix of glass and the metal/dielectric base.
    pub fn is_transmission_mix(&self) -> bool {
        self.glass_weight() < 1.0 || (matches!(self.kind, MaterialKind::Dielectric | MaterialKind::ThinDielectric) && self.transmission_texture.is_some())
    }
}

/// `KHR_lights_punctual` point light: radiant intensity I = color × intensity (W·sr⁻¹).
#[derive(Clone, Debug)]
pub struct PointLight {
    pub position: Vec3,
    pub intensity: Vec3,
}

/// `KHR_lights_punctual` spot light: I = color × intensity along `direction` (the node's −Z),
/// times glTF's falloff between the inner and outer cone angles (radians).
#[derive(Clone, Debug)]
pub struct SpotLight {
    pub position: Vec3,
    pub direction: Vec3,
    pub intensity: Vec3,
    pub inner_cone: f32,
    pub outer_cone: f32,
}

/// `KHR_lights_punctual` directional light: irradiance E = color × intensity (W·m⁻²) on a plane
/// perpendicular to `direction`, the direction the light travels (the node's −Z).
#[derive(Clone, Debug)]
pub struct DirectionalLight {
    pub direction: Vec3,
    pub irradiance: Vec3,
}

/// An equirectangular map of radiance at infinity (row 0 is straight up, +Y), already scaled
/// by its `strength`.
#[derive(Clone, Debug)]
pub struct Environment {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<Vec3>,
}

impl Environment {
    pub fn constant(radiance: Vec3) -> Environment {
        Environment { width: 1, height: 1, texels: vec![radiance] }
    }
}

#[derive(Clone, Debug, Default)]
pub struct Triangle {
    pub p: [Vec3; 3],
    /// Shading normals (glTF `NORMAL`), world space, unit length.
    pub n: Option<[Vec3; 3]>,
    /// Texture coordinates (`TEXCOORD_0`), uv (0, 0) the image's top-left corner.
    pub uv: Option<[Vec2; 3]>,
    pub material: u32,
    /// `TEXCOORD_1`.
    pub uv1: Option<[Vec2; 3]>,
    /// Tangents (xyz, w = the bitangent's sign), world space: the file's `TANGENT` or
    /// MikkTSpace's, present where the material has a normal map.
    pub tangent: Option<[Vec4; 3]>,
}

impl Triangle {
    /// Geometric normal normalize(cross(p1 - p0, p2 - p0)) (scene-semantics.md).
    pub fn geometric_normal(&self) -> Vec3 {
        (self.p[1] - self.p[0]).cross(self.p[2] - self.p[0]).normalize()
    }
    pub fn area(&self) -> f32 {
        0.5 * (self.p[1] - self.p[0]).cross(self.p[2] - self.p[0]).length()
    }
}

#[derive(Clone, Debug)]
pub struct Scene {
    pub path: PathBuf,
    pub triangles: Vec<Triangle>,
    pub materials: Vec<Material>,
    pub textures: Vec<Texture>,
    pub point_lights: Vec<PointLight>,
    pub directional_lights: Vec<DirectionalLight>,
    pub spot_lights: Vec<SpotLight>,
    pub cameras: Vec<Camera>,
    /// Constant background radiance (black unless the scene's extras say otherwise).
    pub background: Vec3,
    /// `scenes[i].extras.environment`: replaces the constant background when present.
    pub environment: Option<Environment>,
    pub warnings: Vec<String>,
}

impl Scene {
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for t in &self.triangles {
            for p in t.p {
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        for l in &self.point_lights {
            lo = lo.min(l.position);
            hi = hi.max(l.position);
        }
        if lo.x > hi.x {
            (Vec3::ZERO, Vec3::ZERO)
        } else {
            (lo, hi)
        }
    }

    /// Bounding sphere (centre, radius) of the geometry: directional lights emit from a disk of
    /// this radius (pbrt's and SmallVCM's scene sphere).
    pub fn bounding_sphere(&self) -> (Vec3, f32) {
        let (lo, hi) = self.bounds();
        (0.5 * (lo + hi), (0.5 * (hi - lo).length()).max(1e-18) * 1.01)
    }

    /// The light at infinity, if any: the environment map, else the constant background.
    pub fn environment_map(&self) -> Option<Environment> {
        match &self.environment {
            Some(e) => Some(e.clone()),
            None if self.background.max_element() > 0.0 => Some(Environment::constant(self.background)),
            None => None,
        }
    }

    pub fn features(&self) -> Features {
        Features::of(self)
    }

    pub fn emissive_triangle_count(&self) -> usize {
        self.triangles
            .iter()
            .filter(|t| self.materials[t.material as usize].is_emissive())
            .count()
    }

    /// The camera to render: the one named, else the first.
    pub fn camera(&self, name: Option<&str>) -> Result<Camera, SceneError> {
        match name {
            None => Ok(self.cameras.first().cloned().unwrap_or_else(|| Camera::framing(self.bounds()))),
            Some(n) => self.cameras.iter().find(|c| c.name.as_deref() == Some(n)).cloned().ok_or_else(|| {
                SceneError::NoSuchCamera {
                    path: self.path.clone(),
                    name: n.to_string(),
                    available: if self.cameras.is_empty() {
                        "no cameras".into()
                    } else {
                        self.cameras
                            .iter()
                            .enumerate()
                            .map(|(i, c)| c.name.clone().unwrap_or_else(|| format!("#{i} (unnamed)")))
                            .collect::<Vec<_>>()
                            .join(", ")
                    },
                }
            }),
        }
    }

    /// Scene-semantics.md: a scene with no light at all is lit by a white background of radiance 1.
    pub(crate) fn apply_no_light_rule(&mut self) {
        if self.emissive_triangle_count() == 0
            && self.point_lights.is_empty()
            && self.directional_lights.is_empty()
            && self.spot_lights.is_empty()
            && self.background == Vec3::ZERO
            && self.environment.is_none()
        {
            self.background = Vec3::ONE;
            self.warnings.push("the scene has no light: lit by a constant white background of radiance 1".into());
        }
    }
}
