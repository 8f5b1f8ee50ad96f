//! The viewer's state, separate from windows and GPUs so it can be tested headless: what each
//! control does (restart accumulation or not), the camera controller, and the convergence plot.

use crate::render::{Integrator, MisHeuristic};
use crate::scene::Camera;
use glam::{Quat, Vec3};

/// What the renderer must do after a control changed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effect {
    /// Nothing to recompute (display only).
    None,
    /// Same pipelines, camera moved: clear the film and start again.
    Reset,
    /// Pipelines or buffers change (integrator, depth, MIS, resolution): rebuild, then start again.
    Rebuild,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    Integrator(Integrator),
    MaxDepth(u32),
    Mis(MisHeuristic),
    ResolutionScale(f32),
    /// Orbit about the target by (yaw, pitch) radians.
    Orbit(f32, f32),
    /// Pan in the image plane, in units of the target distance.
    Pan(f32, f32),
    /// Zoom: multiply the target distance.
    Zoom(f32),
    /// Fly: move along (right, up, forward) in units of the target distance.
    Fly(Vec3),
    Exposure(f32),
    /// Show strategy image k (weighted or not), or None for the combined image.
    Strategy(Option<(usize, bool)>),
    Pause(bool),
}

#[derive(Clone, Debug)]
pub struct ViewerState {
    pub integrator: Integrator,
    pub max_depth: u32,
    pub mis: MisHeuristic,
    pub resolution_scale: f32,
    pub exposure: f32,
    pub strategy: Option<(usize, bool)>,
    pub paused: bool,
    pub camera: Camera,
    /// The point the camera orbits about.
    pub target: Vec3,
    pub plot: ConvergencePlot,
}

impl ViewerState {
    pub fn new(integrator: Integrator, max_depth: u32, camera: Camera, scene_centre: Vec3) -> ViewerState {
        // Orbit about the point the camera looks at, as far away as the scene's centre.
        let distance = (scene_centre - camera.position).dot(camera.forward).max(1e-3);
        let target = camera.position + camera.forward * distance;
        ViewerState {
            integrator,
            max_depth,
            mis: MisHeuristic::Balance,
            resolution_scale: 1.0,
            exposure: 0.0,
            strategy: None,
            paused: false,
            camera,
            target,
            plot: ConvergencePlot::default(),
        }
    }

    pub fn apply(&mut self, action: Action) -> Effect {
        let effect = match action {
            Action::Integrator(i) => change(&mut self.integrator, i, Effect::Rebuild),
            Action::MaxDepth(d) => change(&mut self.max_depth, d.min(1024), Effect::Rebuild),
            Action::Mis(m) => change(&mut self.mis, m, Effect::Rebuild),
            Action::ResolutionScale(s) => change(&mut self.resolution_scale, s.clamp(0.05, 4.0), Effect::Rebuild),
            Action::Exposure(e) => change(&mut self.exposure, e, Effect::None),
            Action::Strategy(s) => change(&mut self.strategy, s, Effect::None),
            Action::Pause(p) => change(&mut self.paused, p, Effect::None),
            Action::Orbit(yaw, pitch) => {
                let offset = self.camera.position - self.target;
                let q = Quat::from_axis_angle(Vec3::Y, -yaw) * Quat::from_axis_angle(self.camera.right, -pitch);
                let new = q * offset;
                // Stop short of the poles, where "up" would flip.
                if new.normalize().dot(Vec3::Y).abs() > 0.995 {
                    return Effect::None;
                }
                self.set_view(self.target + new, self.target)
            }
            Action::Pan(dx, dy) => {
                let d = (self.target - self.camera.position).length();
                let shift = (self.camera.right * -dx + self.camera.up * dy) * d;
                self.set_view(self.camera.position + shift, self.target + shift)
            }
            Action::Zoom(f) => {
                let f = f.clamp(0.1, 10.0);
                self.set_view(self.target + (self.camera.position - self.target) * f, self.target)
            }
            Action::Fly(v) => {
                let d = (self.target - self.camera.position).length();
                let shift = (self.camera.right * v.x + self.camera.up * v.y + self.camera.forward * v.z) * d;
                self.set_view(self.camera.position + shift, self.target + shift)
            }
        };
        if effect != Effect::None {
            self.plot.clear();
        }
        effect
    }

    fn set_view(&mut self, position: Vec3, target: Vec3) -> Effect {
        if !(position.is_finite() && target.is_finite()) || (position - target).length() < 1e-6 {
            return Effect::None;
        }
        let mut c = Camera::look_at(position, target, Vec3::Y, self.camera.yfov);
        c.name = self.camera.name.clone();
        c.aperture_radius = self.camera.aperture_radius;
        c.focus_distance = self.camera.focus_distance;
        self.camera = c;
        self.target = target;
        Effect::Reset
    }
}

fn change<T: PartialEq>(slot: &mut T, value: T, effect: Effect) -> Effect {
    if *slot == value {
        Effect::None
    } else {
        *slot = value;
        effect
    }
}

/// Error against time, log-log: (seconds, reference-free estimate, relMSE against --reference).
#[derive(Clone, Debug, Default)]
pub struct ConvergencePlot {
    pub points: Vec<(f64, f64, Option<f64>)>,
}

impl ConvergencePlot {
    pub fn clear(&mut self) {
        self.points.clear();
    }

    pub fn push(&mut self, seconds: f64, estimate: f64, against_reference: Option<f64>) {
        if seconds > 0.0 && estimate.is_finite() && estimate > 0.0 {
            self.points.push((seconds, estimate, against_reference.filter(|e| e.is_finite() && *e > 0.0)));
        }
    }

    /// The plot's extent in log10 units: ((t0, t1), (e0, e1)).
    pub fn bounds(&self) -> Option<((f64, f64), (f64, f64))> {
        let mut it = self.points.iter().flat_map(|(t, e, r)| std::iter::once((*t, *e)).chain(r.map(|r| (*t, r))));
        let (t, e) = it.next()?;
        let (mut t0, mut t1, mut e0, mut e1) = (t, t, e, e);
        for (t, e) in it {
            t0 = t0.min(t);
            t1 = t1.max(t);
            e0 = e0.min(e);
            e1 = e1.max(e);
        }
        Some(((t0.log10().floor(), t1.log10().ceil().max(t0.log10().floor() + 1.0)), (e0.log10().floor(), e1.log10().ceil().max(e0.log10().floor() + 1.0))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> ViewerState {
        let cam = Camera::look_at(Vec3::new(0.0, 1.0, 5.0), Vec3::new(0.0, 1.0, 0.0), Vec3::Y, 0.7);
        ViewerState::new(Integrator::Pt, 8, cam, Vec3::new(0.0, 1.0, 0.0))
    }

    #[test]
    fn what_restarts_accumulation() {
        let mut s = state();
        assert_eq!(s.apply(Action::Exposure(1.5)), Effect::None);
        assert_eq!(s.apply(Action::Pause(true)), Effect::None);
        assert_eq!(s.apply(Action::Strategy(Some((3, true)))), Effect::None);
        assert_eq!(s.apply(Action::Integrator(Integrator::Bdpt)), Effect::Rebuild);
        assert_eq!(s.apply(Action::Integrator(Integrator::Bdpt)), Effect::None, "no change, no restart");
        assert_eq!(s.apply(Action::MaxDepth(4)), Effect::Rebuild);
        assert_eq!(s.apply(Action::Mis(MisHeuristic::Power)), Effect::Rebuild);
        assert_eq!(s.apply(Action::ResolutionScale(0.5)), Effect::Rebuild);
        assert_eq!(s.apply(Action::Orbit(0.1, 0.0)), Effect::Reset);
        assert_eq!(s.apply(Action::Pan(0.01, 0.0)), Effect::Reset);
        assert_eq!(s.apply(Action::Zoom(0.9)), Effect::Reset);
        assert_eq!(s.apply(Action::Fly(Vec3::Z * 0.1)), Effect::Reset);
    }

    #[test]
    fn camera_controls_move_the_camera_as_named() {
        let mut s = state();
        let d0 = (s.camera.position - s.target).length();
        s.apply(Action::Zoom(0.5));
        assert!(((s.camera.position - s.target).length() - 0.5 * d0).abs() < 1e-4);
        let before = s.camera.position;
        s.apply(Action::Orbit(0.3, 0.0));
        assert!(((s.camera.position - s.target).length() - 0.5 * d0).abs() < 1e-4, "orbit keeps the distance");
        assert!((s.camera.position - before).length() > 0.1);
        assert!((s.camera.forward - (s.target - s.camera.position).normalize()).length() < 1e-5, "still looks at the target");
        let t = s.target;
        s.apply(Action::Fly(Vec3::Z * 0.2));
        assert!((s.target - t).dot(s.camera.forward) > 0.0, "fly forward moves forward");
        let mut t = state();
        assert_eq!(t.apply(Action::Orbit(0.0, std::f32::consts::FRAC_PI_2)), Effect::None, "no flip over the pole");
    }

    #[test]
    fn plot_restarts_with_accumulation_and_keeps_log_bounds() {
        let mut s = state();
        s.plot.push(0.1, 0.5, None);
        s.plot.push(1.0, 0.05, Some(0.04));
        s.plot.push(0.0, 1.0, None); // no time yet: not plotted
        assert_eq!(s.plot.points.len(), 2);
        assert_eq!(s.plot.bounds(), Some(((-1.0, 0.0), (-2.0, 0.0))));
        s.apply(Action::Exposure(2.0));
        assert_eq!(s.plot.points.len(), 2, "exposure keeps the plot");
        s.apply(Action::Zoom(0.8));
        assert!(s.plot.points.is_empty(), "a restart clears it");
    }
}
