use glam::{Mat4, Vec3};

/// Perspective camera: looks along its node's −Z with +Y up (glTF). A pinhole unless
/// `aperture_radius` > 0 (thin lens, issue 4).
#[derive(Clone, Debug)]
pub struct Camera {
    pub name: Option<String>,
    pub position: Vec3,
    /// Unit basis: right (+X), up (+Y), forward (−Z of the node).
    pub right: Vec3,
    pub up: Vec3,
    pub forward: Vec3,
    /// Vertical field of view, radians.
    pub yfov: f32,
    pub aperture_radius: f32,
    pub focus_distance: f32,
}

impl Camera {
    /// From a node's world matrix; scale and shear are removed (Gram–Schmidt).
    pub fn from_world(name: Option<String>, world: Mat4, yfov: f32) -> Camera {
        let position = world.transform_point3(Vec3::ZERO);
        let forward = (-world.transform_vector3(Vec3::Z)).normalize();
        let up0 = world.transform_vector3(Vec3::Y);
        let right = forward.cross(up0).normalize();
        let up = right.cross(forward);
        Camera { name, position, right, up, forward, yfov, aperture_radius: 0.0, focus_distance: 1.0 }
    }

    pub fn look_at(position: Vec3, target: Vec3, up: Vec3, yfov: f32) -> Camera {
        let forward = (target - position).normalize();
        let right = forward.cross(up).normalize();
        let up = right.cross(forward);
        Camera { name: None, position, right, up, forward, yfov, aperture_radius: 0.0, focus_distance: 1.0 }
    }

    /// Default camera of scene-semantics.md: yfov 40°, on the +Z side of the bounding box looking
    /// at its centre, far enough back that the box's bounding sphere fits the vertical field.
    pub fn framing((lo, hi): (Vec3, Vec3)) -> Camera {
        let yfov = 40f32.to_radians();
        let centre = 0.5 * (lo + hi);
        let radius = (0.5 * (hi - lo).length()).max(1e-3);
        let distance = radius / (0.5 * yfov).sin();
        let mut c = Camera::look_at(centre + Vec3::Z * distance, centre, Vec3::Y, yfov);
        c.name = Some("default".into());
        c
    }

    pub fn is_pinhole(&self) -> bool {
        self.aperture_radius <= 0.0
    }
}
