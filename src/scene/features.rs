use super::{AlphaMode, MaterialKind, Scene};
use std::fmt;

/// What a scene needs simulated, computed once per scene; pipelines are built from it so that a
/// scene pays only for its own features (WGSL `override` switches and shader composition).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Features {
    pub lambertian: bool,
    pub pbr: bool,
    /// A metal/dielectric material whose GGX lobe can be rough (α ≥ the shaders' DELTA_ALPHA):
    /// without one, every specular lobe is a mirror and the microfacet code is left out.
    pub pbr_rough: bool,
    /// A metal/dielectric material with a diffuse base (metallic below 1 somewhere).
    pub pbr_diffuse: bool,
    pub dielectric: bool,
    pub thin_dielectric: bool,
    /// glTF's transmission mix (factor below 1, or a transmission texture).
    pub transmission_mix: bool,
    /// A solid or thin dielectric that can be rough (else every glass is smooth: delta lobes only).
    pub glass_rough: bool,
    /// A solid dielectric with Beer–Lambert attenuation.
    pub absorption: bool,
    pub area_lights: bool,
    pub point_lights: bool,
    pub spot_lights: bool,
    pub directional_lights: bool,
    pub shading_normals: bool,
    /// A light at infinity: an environment map or a constant background.
    pub environment: bool,
    pub thin_lens: bool,
    pub textures: bool,
    /// Tangent-space normal maps (with tangents on their triangles).
    pub normal_maps: bool,
    /// Alpha MASK or BLEND: cut-out and stochastic surfaces, tested in traversal.
    pub alpha: bool,
    /// A texture reads TEXCOORD_1.
    pub uv1: bool,
}

impl Features {
    pub fn of(scene: &Scene) -> Features {
        Features {
            lambertian: scene.materials.iter().any(|m| m.kind == MaterialKind::Lambertian),
            // glTF's transmission mix needs the metal/dielectric code too.
            pbr: scene.materials.iter().any(|m| m.kind == MaterialKind::Pbr || m.is_transmission_mix()),
            // A transmission mix's metal/dielectric part has its roughness and a diffuse base.
            pbr_rough: scene.materials.iter().any(|m| (m.kind == MaterialKind::Pbr || m.is_transmission_mix()) && m.may_be_rough()),
            pbr_diffuse: scene.materials.iter().any(|m| (m.kind == MaterialKind::Pbr && m.may_be_nonmetal()) || m.is_transmission_mix()),
            dielectric: scene.materials.iter().any(|m| m.kind == MaterialKind::Dielectric),
            thin_dielectric: scene.materials.iter().any(|m| m.kind == MaterialKind::ThinDielectric),
            transmission_mix: scene.materials.iter().any(|m| m.is_transmission_mix()),
            glass_rough: scene.materials.iter().any(|m| m.is_dielectric() && m.may_be_rough()),
            absorption: scene.materials.iter().any(|m| m.kind == MaterialKind::Dielectric && m.sigma.max_element() > 0.0),
            area_lights: scene.emissive_triangle_count() > 0,
            point_lights: !scene.point_lights.is_empty(),
            spot_lights: !scene.spot_lights.is_empty(),
            directional_lights: !scene.directional_lights.is_empty(),
            shading_normals: scene.triangles.iter().any(|t| t.n.is_some()),
            environment: scene.environment.is_some() || scene.background.max_element() > 0.0,
            thin_lens: scene.cameras.iter().any(|c| !c.is_pinhole()),
            textures: !scene.textures.is_empty(),
            normal_maps: !scene.textures.is_empty() && scene.triangles.iter().any(|t| t.tangent.is_some() && scene.materials[t.material as usize].normal_texture.is_some()),
            alpha: scene.materials.iter().any(|m| m.alpha_mode != AlphaMode::Opaque),
            uv1: !scene.textures.is_empty() && scene.materials.iter().any(|m| m.texture_refs().iter().flatten().any(|r| r.uv_set == 1)),
        }
    }

    /// Whether next-event estimation has anything to sample.
    pub fn has_lights(&self) -> bool {
        self.area_lights || self.point_lights || self.spot_lights || self.directional_lights || self.environment
    }
}

impl fmt::Display for Features {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut on = Vec::new();
        let mut push = |b: bool, s: &'static str| {
            if b {
                on.push(s)
            }
        };
        push(self.lambertian, "material:lambertian");
        push(self.pbr, "material:ggx-metal/dielectric");
        push(self.pbr_rough, "material:rough-ggx");
        push(self.pbr_diffuse, "material:diffuse-base");
        push(self.dielectric, "material:glass");
        push(self.thin_dielectric, "material:thin-glass");
        push(self.glass_rough, "material:rough-glass");
        push(self.transmission_mix, "material:transmission-mix");
        push(self.absorption, "volume:absorption");
        push(self.area_lights, "light:area");
        push(self.point_lights, "light:point");
        push(self.spot_lights, "light:spot");
        push(self.directional_lights, "light:directional");
        push(self.shading_normals, "shading-normals");
        push(self.environment, "light:environment");
        push(self.thin_lens, "camera:thin-lens");
        push(self.textures, "textures");
        push(self.normal_maps, "normal-maps");
        push(self.alpha, "alpha");
        push(self.uv1, "texcoord-1");
        write!(f, "{}", if on.is_empty() { "none".to_string() } else { on.join(" ") })
    }
}
