//! The gear scene: every body of a gear set tessellated once into triangles in its own
//! frame, and the per-frame transforms and contact lights that move and colour it.
//!
//! Bodies: 0 carrier, 1 ring, 2 sun, 3.. planets. Each gear is the strip between its
//! involute outline ([`GearShape::outline`], star-shaped) and its root circle (the teeth,
//! one light slot per tooth), and between the root circle and a bore or housing circle
//! (the body). The carrier is a hub, arms and pins; the lines of action ride on it.

use std::f64::consts::{PI, TAU};
use std::sync::atomic::{AtomicU64, Ordering};

use bytemuck::{Pod, Zeroable};
use glam::DVec2;

use crate::dynamics::Pose;
use crate::gearset::GearSet;
use crate::gearset::errors::{ErrorGear, ManufacturingError};
use crate::gearset::geometry::{GearShape, GearShapes, planet_tooth_angle_rad};
use crate::mesh::excitation::pin_displacements_m;
use crate::mesh::{Fault, FaultKind, Gear, MeshKind, MeshModel};

/// Bodies the pass can move: carrier, ring, sun and up to 13 planets.
pub const MAX_BODIES: usize = 16;
/// Tooth light slots (slot 0 is "no tooth").
pub const MAX_SLOTS: usize = 1024;
/// Body index of the carrier.
pub const CARRIER: u32 = 0;
/// Body index of the ring.
pub const RING: u32 = 1;
/// Body index of the sun (the planets follow from 3).
pub const SUN: u32 = 2;
/// Vertex flags, mirrored in `shaders/gears.wgsl`.
pub const FLAG_BROKEN: u32 = 1;
/// Vertex flag: shaded by its tooth light.
pub const FLAG_SHADE: u32 = 2;
/// Vertex flag: part of a line of action.
pub const FLAG_LINE_OF_ACTION: u32 = 4;

/// One vertex of the scene (mirrors `VertexIn` in `shaders/gears.wgsl`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// Position in the body's own frame, m.
    pub pos_m: [f32; 2],
    /// The body that moves it (carrier, ring, sun, planets from 3).
    pub body: u32,
    /// Tooth light slot, 0 for none.
    pub slot: u32,
    /// `FLAG_*` bits.
    pub flags: u32,
}

/// A tessellated gear set.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Changes whenever the geometry does (the pass re-uploads on a new id).
    pub id: u64,
    /// Every body's triangles, in body frames.
    pub vertices: Vec<Vertex>,
    /// First light slot of tooth 1 of the ring, the sun and each planet.
    pub ring_slot: u32,
    /// First light slot of the sun's tooth 1.
    pub sun_slot: u32,
    /// First light slot of each planet's tooth 1.
    pub planet_slot: Vec<u32>,
    /// Radius of the ring housing, m: what "fit to view" shows.
    pub extent_m: f64,
    /// Tip radius of the planets, m (where labels of planet teeth go).
    pub planet_tip_m: f64,
    teeth: [u32; 3],
}

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// What a triangle belongs to: body, tooth light slot and flags.
#[derive(Clone, Copy)]
struct Part {
    body: u32,
    slot: u32,
    flags: u32,
}

impl Part {
    fn of(body: u32) -> Self {
        Self {
            body,
            slot: 0,
            flags: 0,
        }
    }
}

/// Segments of an external gear's body annulus (bore to near the root circle): the bore's
/// polygon deviates from its circle by 0.5 % of its radius.
const BODY_SEGMENTS: u32 = 32;
/// Radial width of the body's band at the root circle, as a fraction of the root radius:
/// wide enough to hide the coarse annulus's polygon (1 − cos(π/32) = 0.48 % < 2 %).
const ROOT_BAND: f64 = 0.02;

struct Builder {
    v: Vec<Vertex>,
    next_slot: u32,
}

impl Builder {
    fn tri(&mut self, pts: [DVec2; 3], part: Part) {
        for p in pts {
            self.v.push(Vertex {
                pos_m: p.as_vec2().to_array(),
                body: part.body,
                slot: part.slot,
                flags: part.flags,
            });
        }
    }

    fn quad(&mut self, [a, b, c, d]: [DVec2; 4], part: Part) {
        self.tri([a, b, c], part);
        self.tri([a, c, d], part);
    }

    fn disk(&mut self, centre: DVec2, r: f64, part: Part) {
        let n = 48;
        for i in 0..n {
            let a0 = TAU * f64::from(i) / f64::from(n);
            let a1 = TAU * f64::from(i + 1) / f64::from(n);
            let p = |a: f64| centre + r * DVec2::from_angle(a);
            self.tri([centre, p(a0), p(a1)], part);
        }
    }

    /// A segment of width `w` from `a` to `b`.
    fn bar(&mut self, a: DVec2, b: DVec2, w: f64, part: Part) {
        let n = (b - a).perp().normalize_or_zero() * (w / 2.0);
        self.quad([a + n, b + n, b - n, a - n], part);
    }

    /// The annulus between radii `r_in_m` and `r_out_m` (either may be 0) as `n` quads.
    fn annulus(&mut self, r_in_m: f64, r_out_m: f64, n: u32, part: Part) {
        let at = |r: f64, i: u32| r * DVec2::from_angle(TAU * f64::from(i) / f64::from(n));
        for i in 0..n {
            self.quad(
                [
                    at(r_in_m, i),
                    at(r_out_m, i),
                    at(r_out_m, i + 1),
                    at(r_in_m, i + 1),
                ],
                part,
            );
        }
    }

    /// A gear: the body between `inner_m` (a bore, or the ring's housing) and the root
    /// circle, then each tooth over it (slot per tooth).
    ///
    /// Few and wide triangles, for a software rasteriser (which shades every 4 × 4 block a
    /// triangle touches, however little of it is covered): each tooth is cut across into
    /// trapezoids between its two flanks' points at the same radius (the outline samples
    /// both flanks at one list of radii, mirror images: every trapezoid is convex), and
    /// the body is two annuli: a thin band at the root circle of 4 segments a tooth, and
    /// the rest in [`BODY_SEGMENTS`] (external gears; the ring: max(z, 96), its housing
    /// being the outline there). The band reaches past the root circle by at most a
    /// half-pitch chord's sagitta (under 0.1 % of the root radius), so that it covers the
    /// strip between a tooth's base chord and the root circle: no gap opens between the
    /// two (external gears: the band's outer polygon is circumscribed; the ring: its inner
    /// polygon lies inside the circle of the teeth's base chords). The coarse annulus
    /// overlaps the band and stays under it (the radii below), so the root side shows
    /// only the band's polygon.
    fn gear(
        &mut self,
        g: &GearShape,
        first_tooth_rad: f64,
        faulted: &[(u32, f64)],
        inner_m: f64,
        body: u32,
    ) -> u32 {
        let (root, _) = g.root_tip_radii_m();
        let fine = 4 * g.teeth;
        let half_step = |n: u32| (PI / f64::from(n)).cos();
        if g.internal {
            // Band [root cos(π/z), root (1 + ε)]; the housing annulus from inside the
            // band's outer chords: (1 + ε) cos(π/4z) cos(π/n) ≥ 1 keeps its inner chords
            // outside the root circle.
            let coarse = g.teeth.max(96);
            let band_out = root * (1.0 + ROOT_BAND);
            self.annulus(root * half_step(g.teeth), band_out, fine, Part::of(body));
            let start = band_out * half_step(fine);
            self.annulus(start, inner_m, coarse, Part::of(body));
        } else {
            // Band [root (1 − ε), root / cos(π/4z)]; the bore annulus to just past the
            // band's inner chords: its outer chords reach root (1 − ε) and its vertices
            // root (1 − ε)/cos(π/n) ≤ root.
            let band_in = root * (1.0 - ROOT_BAND);
            self.annulus(band_in, root / half_step(fine), fine, Part::of(body));
            let end = band_in / half_step(BODY_SEGMENTS);
            self.annulus(inner_m, end, BODY_SEGMENTS, Part::of(body));
        }
        let first_slot = self.next_slot;
        for k in 1..=g.teeth {
            let centre = first_tooth_rad + f64::from(k - 1) * TAU / f64::from(g.teeth);
            let fault = faulted.iter().find(|b| b.0 == k);
            let cut = fault.map_or(0.0, |b| b.1);
            let tooth = Part {
                body,
                slot: Scene::slot(first_slot, k) as u32,
                flags: if fault.is_some() { FLAG_BROKEN } else { 0 },
            };
            // The outline runs up one flank and down the other at the same radii.
            let pts: Vec<DVec2> = g.tooth(centre, cut).into_iter().map(DVec2::from).collect();
            let (minus, plus) = pts.split_at(pts.len() / 2);
            for (m, p) in minus.windows(2).zip(plus.windows(2).rev()) {
                self.quad([m[0], m[1], p[0], p[1]], tooth);
            }
        }
        self.next_slot = (first_slot + g.teeth).min(MAX_SLOTS as u32);
        first_slot
    }
}

impl Scene {
    /// Tessellates `gs` with its faulted teeth in red: a broken tooth truncated by p, a
    /// crack as a line from the root, a spall as a notch in the flank.
    pub fn build(gs: &GearSet, faults: &[Fault]) -> Self {
        let on = |g: Gear| -> Vec<(u32, f64)> {
            faults
                .iter()
                .filter(|f| f.at.gear == g && !f.is_noop())
                .map(|f| match f.kind {
                    FaultKind::Break(b) => (f.at.tooth, b.size),
                    _ => (f.at.tooth, 0.0),
                })
                .collect()
        };
        let mut b = Builder {
            v: Vec::new(),
            next_slot: 1,
        };
        let shapes = GearShapes::of(gs);
        let GearShapes { sun, ring, planet } = shapes;
        let housing = shapes.housing_radius_m();
        let rc = gs.carrier_radius_m;
        let (planet_root, _) = planet.root_tip_radii_m();
        // Carrier plate: hub and arms, under everything.
        b.disk(DVec2::ZERO, 0.45 * rc, Part::of(CARRIER));
        for &psi in &gs.planet_angles_rad {
            b.bar(
                DVec2::ZERO,
                rc * DVec2::from_angle(psi),
                0.5 * planet_root,
                Part::of(CARRIER),
            );
        }
        let ring_slot = b.gear(&ring, 0.0, &on(Gear::Ring), housing, RING);
        let (sun_root, _) = sun.root_tip_radii_m();
        let sun_slot = b.gear(&sun, 0.0, &on(Gear::Sun), 0.3 * sun_root, SUN);
        let mut planet_slot = Vec::with_capacity(gs.planet_count());
        for p in 0..gs.planet_count() {
            let body = SUN + 1 + p as u32;
            planet_slot.push(b.gear(
                &planet,
                planet_tooth_angle_rad(gs, p, 1),
                &on(Gear::Planet(p)),
                0.3 * planet_root,
                body,
            ));
        }
        // Cracks and spalls as dark lines on their teeth, in the gear's frame.
        for f in faults.iter().filter(|f| !f.is_noop()) {
            if matches!(f.kind, FaultKind::Break(_)) {
                continue;
            }
            let mark = f.mark(gs);
            let body = match mark.gear {
                Gear::Ring => RING,
                Gear::Sun => SUN,
                Gear::Planet(p) => SUN + 1 + p as u32,
            };
            let part = Part {
                flags: FLAG_SHADE,
                ..Part::of(body)
            };
            for w in mark.points_m.windows(2) {
                b.bar(
                    DVec2::from(w[0]),
                    DVec2::from(w[1]),
                    0.15 * planet_root / f64::from(gs.teeth.planet),
                    part,
                );
            }
        }
        // Pins on top of the planets, then the lines of action (carrier frame).
        for &psi in &gs.planet_angles_rad {
            b.disk(
                rc * DVec2::from_angle(psi),
                0.22 * planet_root,
                Part {
                    flags: FLAG_SHADE,
                    ..Part::of(CARRIER)
                },
            );
        }
        let w = 0.006 * housing;
        for (a, bb) in lines_of_action(gs) {
            let line = Part {
                flags: FLAG_LINE_OF_ACTION,
                ..Part::of(CARRIER)
            };
            b.bar(a, bb, w, line);
        }
        Self {
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            vertices: b.v,
            ring_slot,
            sun_slot,
            planet_slot,
            extent_m: housing,
            planet_tip_m: planet.root_tip_radii_m().1,
            teeth: [gs.teeth.ring, gs.teeth.sun, gs.teeth.planet],
        }
    }

    /// Light slot of tooth `tooth` (1-based) of a gear whose tooth 1 has slot `first`.
    fn slot(first: u32, tooth: u32) -> usize {
        let s = first as usize + tooth as usize - 1;
        if s < MAX_SLOTS { s } else { 0 }
    }

    /// The per-frame transforms and lights of `pose`; translations of the vibration
    /// (displacement from the rigid position) are multiplied by `exaggeration`, and so
    /// are the gear set's assembly errors, drawn where they put the gears: a planet's pin
    /// error (and the carrier's run-out, as the pins it moves) shifts the planet from its
    /// nominal place, a gear's run-out offsets its centre towards the eccentricity, which
    /// turns with the gear ([`crate::gearset::errors`]). Pitch and profile errors are
    /// tooth-scale: not drawn.
    pub fn frame(&self, gs: &GearSet, mesh: &MeshModel, pose: &Pose, exaggeration: f64) -> Frame {
        let mut f = Frame {
            bodies: vec![[0.0; 3]; 3 + pose.planets.len()],
            lights: vec![0.0; MAX_SLOTS],
        };
        let shake = |q: [f64; 3]| [q[0] * exaggeration, q[1] * exaggeration, q[2]];
        f.bodies[CARRIER as usize] = shake(pose.carrier);
        f.bodies[RING as usize] = shake(pose.ring);
        f.bodies[SUN as usize] = shake(pose.sun);
        let errors = AssemblyErrors::of(gs);
        if let Some(errors) = &errors {
            for (body, gear, angle) in [
                (RING as usize, ErrorGear::Ring, pose.ring[2]),
                (SUN as usize, ErrorGear::Sun, pose.sun[2]),
            ] {
                let e = errors.run_out_m(gear, angle) * exaggeration;
                f.bodies[body][0] += e.x;
                f.bodies[body][1] += e.y;
            }
        }
        let th_c = pose.carrier[2];
        let [z_ring, z_sun, z_planet] = self.teeth.map(f64::from);
        for (i, pl) in pose.planets.iter().enumerate() {
            let orbit = gs.planet_angles_rad[i] + th_c;
            let nominal = gs.carrier_radius_m * DVec2::from_angle(orbit);
            let shaken = DVec2::new(pl[0], pl[1]) - nominal;
            let at = match &errors {
                Some(e) => {
                    let (radial, tangential) = e.pins_m[i];
                    let pin = DVec2::from_angle(orbit).rotate(DVec2::new(radial, tangential));
                    let error = pin + e.run_out_m(ErrorGear::Planet(i), pl[2]);
                    nominal + (shaken + error) * exaggeration
                }
                None => nominal + shaken * exaggeration,
            };
            f.bodies[3 + i] = [at.x, at.y, pl[2]];
            let spin = pl[2] - th_c;
            for kind in [MeshKind::Sun, MeshKind::Ring] {
                let pairs = mesh.contacts(kind, i, spin);
                let total: f64 = pairs.iter().map(|c| c.stiffness_n_per_m).sum();
                for c in pairs {
                    let share = if total > 0.0 {
                        c.stiffness_n_per_m / total
                    } else {
                        0.0
                    };
                    let light = 1.0 + share as f32;
                    f.lights[Self::slot(self.planet_slot[i], c.planet_tooth)] = light;
                    // The mating tooth: the planet tooth's offset from the mesh direction,
                    // in pitches, rolled onto the other gear (opposite sense on the sun).
                    let tooth_at = pl[2] + planet_tooth_angle_rad(gs, i, c.planet_tooth);
                    let (facing, sense, z, body_angle, first) = match kind {
                        MeshKind::Sun => (orbit + PI, -1.0, z_sun, pose.sun[2], self.sun_slot),
                        MeshKind::Ring => (orbit, 1.0, z_ring, pose.ring[2], self.ring_slot),
                    };
                    let offset = (tooth_at - facing + PI).rem_euclid(TAU) - PI;
                    let pitches = offset * z_planet / TAU;
                    let mate = orbit + sense * pitches * TAU / z - body_angle;
                    let k = (mate * z / TAU).round().rem_euclid(z) as u32 + 1;
                    f.lights[Self::slot(first, k)] = light;
                }
            }
        }
        f
    }
}

/// The assembly errors the gear view draws: each planet's pin displacement and every
/// run-out.
struct AssemblyErrors<'a> {
    /// Each planet's (radial, tangential) pin displacement, m.
    pins_m: Vec<(f64, f64)>,
    errors: &'a [ManufacturingError],
}

impl<'a> AssemblyErrors<'a> {
    /// None for a gear set without errors (its frames as before, to the bit).
    fn of(gs: &'a GearSet) -> Option<Self> {
        (!gs.errors.is_empty()).then(|| Self {
            pins_m: pin_displacements_m(gs),
            errors: &gs.errors,
        })
    }

    /// The offset of `gear`'s centre by its run-outs at its absolute angle `angle_rad`,
    /// m: the eccentricity e turns with the gear, at `angle + phase`.
    fn run_out_m(&self, gear: ErrorGear, angle_rad: f64) -> DVec2 {
        self.errors
            .iter()
            .filter_map(|e| match e {
                ManufacturingError::RunOut(r) if r.gear == gear => {
                    Some(r.amplitude_m * DVec2::from_angle(angle_rad + r.phase_rad))
                }
                _ => None,
            })
            .sum()
    }
}

/// One frame of the scene: body poses (x m, y m, angle rad) and tooth lights.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Per body: x (m), y (m), angle (rad).
    pub bodies: Vec<[f64; 3]>,
    /// Per slot: 0 out of contact, 1 + share of its mesh's stiffness in contact.
    pub lights: Vec<f32>,
}

/// The line of action of every mesh, in the carrier frame: tangent to both base circles
/// (crossed for the sun mesh, uncrossed for the ring mesh) on the loaded flanks
/// (`flank_sign`). Where the base radii do not fit the centre distance (Table 1's radii
/// reading), the pressure angle is used instead of the operating one.
pub fn lines_of_action(gs: &GearSet) -> Vec<(DVec2, DVec2)> {
    let a = gs.carrier_radius_m;
    let (rs, rp, rr) = (
        gs.sun_base_radius_m,
        gs.planet_base_radius_m,
        gs.ring_base_radius_m,
    );
    let angle = |c: f64| {
        if c.abs() < 1.0 {
            c.acos()
        } else {
            gs.pressure_angle_rad
        }
    };
    let s = if gs.flank_sign < 0.0 { -1.0 } else { 1.0 };
    let mut out = Vec::new();
    for &psi in &gs.planet_angles_rad {
        let centre = a * DVec2::from_angle(psi);
        let us = DVec2::from_angle(psi - s * angle((rs + rp) / a));
        out.push((rs * us, centre - rp * us));
        let ur = DVec2::from_angle(psi + s * angle((rr - rp) / a));
        out.push((rr * ur, centre + rp * ur));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{RunConfig, Simulation};

    /// The pin error and the run-outs are drawn where they put the gears, × the
    /// exaggeration: the same pose, with errors and without, differs by exactly the
    /// errors' displacements (to 1e-12 m of rounding on metre-sized numbers).
    #[test]
    fn assembly_errors_are_drawn_exaggerated() {
        let perfect = yang();
        let mut gs = yang();
        let specs = [
            "pin@planet1,tangential_um=10,radial_um=-4",
            "runout@sun,amplitude_um=12,phase_deg=90",
        ];
        crate::gearset::errors::add_specs(&mut gs, &specs.map(String::from)).unwrap();
        let mesh = MeshModel::healthy(&perfect);
        let mut sim = Simulation::new(&perfect, &RunConfig::paper(237.0));
        for _ in 0..200 {
            sim.next_sample().unwrap();
        }
        let pose = Pose::of(&sim, &perfect);
        let scene = Scene::build(&perfect, &[]);
        let ex = 1000.0;
        let (a, b) = (
            scene.frame(&perfect, &mesh, &pose, ex),
            scene.frame(&gs, &mesh, &pose, ex),
        );
        let moved = |body: usize| {
            DVec2::new(
                b.bodies[body][0] - a.bodies[body][0],
                b.bodies[body][1] - a.bodies[body][1],
            )
        };
        let orbit = gs.planet_angles_rad[0] + pose.carrier[2];
        let pin = DVec2::from_angle(orbit).rotate(DVec2::new(-4e-6, 10e-6)) * ex;
        assert!(
            (moved(3) - pin).length() < 1e-12,
            "{:?} vs {pin:?}",
            moved(3)
        );
        let sun = 12e-6 * ex * DVec2::from_angle(pose.sun[2] + std::f64::consts::FRAC_PI_2);
        assert!(
            (moved(SUN as usize) - sun).length() < 1e-12,
            "{:?}",
            moved(SUN as usize)
        );
        // Planets 2 and 3 and the ring have no error: drawn as before, to the bit.
        assert_eq!(a.bodies[4], b.bodies[4]);
        assert_eq!(a.bodies[RING as usize], b.bodies[RING as usize]);
    }

    fn yang() -> GearSet {
        GearSet::load("yang2017").unwrap()
    }

    #[test]
    fn tessellation_covers_every_body_and_flags_only_the_broken_tooth() {
        let gs = yang();
        let s = Scene::build(&gs, &[Fault::planet_break(1, 7, 0.5)]);
        assert_eq!(s.vertices.len() % 3, 0);
        for body in 0..3 + gs.planet_count() as u32 {
            assert!(
                s.vertices.iter().any(|v| v.body == body),
                "body {body} has no triangles"
            );
        }
        // Slots: ring 1..=96, sun 97..=123, planets 35 each after that.
        assert_eq!((s.ring_slot, s.sun_slot), (1, 97));
        assert_eq!(s.planet_slot, vec![124, 159, 194]);
        let flagged: Vec<&Vertex> = s
            .vertices
            .iter()
            .filter(|v| v.flags & FLAG_BROKEN != 0)
            .collect();
        assert!(!flagged.is_empty());
        // Planet 2 is body 4; its tooth 7 is slot 159 + 6.
        assert!(flagged.iter().all(|v| v.body == 4 && v.slot == 165));
        // The truncated tooth reaches only halfway from root to tip.
        let (root, tip) = GearShapes::of(&gs).planet.root_tip_radii_m();
        let reach = flagged
            .iter()
            .map(|v| f64::from(v.pos_m[0]).hypot(f64::from(v.pos_m[1])))
            .fold(0.0, f64::max);
        assert!(
            (reach - (root + tip) / 2.0).abs() < 1e-6,
            "reach {reach}, root {root}, tip {tip}"
        );
    }

    #[test]
    fn contact_lights_share_each_mesh_and_darken_the_lost_arc() {
        let gs = yang();
        let broken = [Fault::planet_break(0, 1, 1.0)];
        let scene = Scene::build(&gs, &broken);
        let mesh = MeshModel::new(&gs, &broken).unwrap();
        let mut sim = Simulation::new(&gs, &RunConfig::paper(237.0).with_breakage(0, 1, 1.0));
        // Run until planet 1's tooth 1 is inside the sun mesh's path of contact (not at its
        // very start, x = 0, where even a broken pair still touches).
        let tooth_one_inside = |sim: &Simulation| {
            let spin = Pose::of(sim, &gs).planets[0][2]
                - sim.state().displacement[crate::dynamics::model::CARRIER + 2];
            mesh.contacts(MeshKind::Sun, 0, spin)
                .iter()
                .any(|c| c.planet_tooth == 1 && c.position > 0.05)
        };
        let mut steps = 0;
        while !tooth_one_inside(&sim) {
            sim.next_sample().unwrap();
            steps += 1;
            assert!(steps < 200_000, "tooth 1 never met the sun in 5 s");
        }
        let pose = Pose::of(&sim, &gs);
        let f = scene.frame(&gs, &mesh, &pose, 1.0);
        for p in 0..gs.planet_count() {
            let slots = scene.planet_slot[p] as usize..scene.planet_slot[p] as usize + 35;
            let lit: Vec<f32> = f.lights[slots]
                .iter()
                .copied()
                .filter(|&l| l > 0.0)
                .collect();
            // Two meshes, 1–2 pairs each (ε = 1.24), shares of each mesh summing to 1
            // (planet 1's sun mesh may carry less: its broken tooth is in it).
            assert!((2..=4).contains(&lit.len()), "planet {p}: {lit:?}");
            let total: f32 = lit.iter().map(|l| l - 1.0).sum();
            if p > 0 {
                assert!((total - 2.0).abs() < 1e-5, "planet {p}: {lit:?}");
            }
        }
        // Planet 1's tooth 1 (p = 1) is in the sun mesh and carries nothing: lit dark.
        assert_eq!(f.lights[scene.planet_slot[0] as usize], 1.0);
        // Every mating tooth on the sun and ring is lit too.
        let sun_lit = f.lights[97..124].iter().filter(|&&l| l > 0.0).count();
        let ring_lit = f.lights[1..97].iter().filter(|&&l| l > 0.0).count();
        assert!(
            (3..=6).contains(&sun_lit) && (3..=6).contains(&ring_lit),
            "sun {sun_lit}, ring {ring_lit}"
        );
        // The planets sit on the carrier radius to within their vibration (< 0.1 mm).
        for b in &f.bodies[3..] {
            assert!((b[0].hypot(b[1]) - gs.carrier_radius_m).abs() < 1e-4);
        }
    }

    #[test]
    fn lines_of_action_touch_both_base_circles() {
        let gs = yang();
        for (i, (a, b)) in lines_of_action(&gs).into_iter().enumerate() {
            let psi = gs.planet_angles_rad[i / 2];
            let c = [
                gs.carrier_radius_m * psi.cos(),
                gs.carrier_radius_m * psi.sin(),
            ];
            let outer = if i % 2 == 0 {
                gs.sun_base_radius_m
            } else {
                gs.ring_base_radius_m
            };
            assert!((a[0].hypot(a[1]) - outer).abs() < 1e-12);
            assert!(((b[0] - c[0]).hypot(b[1] - c[1]) - gs.planet_base_radius_m).abs() < 1e-12);
            // Tangent at both ends: the segment is perpendicular to both radii.
            let d = [b[0] - a[0], b[1] - a[1]];
            let len = d[0].hypot(d[1]);
            assert!(
                (d[0] * a[0] + d[1] * a[1]).abs() / (len * outer) < 1e-9,
                "line {i}"
            );
            let rb = [b[0] - c[0], b[1] - c[1]];
            assert!(
                (d[0] * rb[0] + d[1] * rb[1]).abs() / (len * gs.planet_base_radius_m) < 1e-9,
                "line {i}"
            );
        }
    }
}
