//! The gear scene's tessellation against the outlines it draws: every gear fills exactly
//! its teeth and its body, with no gap where the teeth meet the body.
#![cfg(feature = "gui")]

use std::f64::consts::TAU;

use gearscope::gearset::GearSet;
use gearscope::gearset::geometry::{GearShapes, planet_tooth_angle_rad};
use gearscope::mesh::Fault;
use gearscope::render::Scene;
use gearscope::render::scene::{RING, SUN};
use glam::DVec2;

/// Whether `p` is in triangle `t` (either orientation, edges included).
fn in_triangle(t: &[DVec2; 3], p: DVec2) -> bool {
    let side = |a: DVec2, b: DVec2| (b - a).perp_dot(p - a);
    let d = [side(t[0], t[1]), side(t[1], t[2]), side(t[2], t[0])];
    d.iter().all(|&x| x >= 0.0) || d.iter().all(|&x| x <= 0.0)
}

/// Whether `p` is inside the closed polygon `poly` (even–odd rule).
fn in_polygon(poly: &[DVec2], p: DVec2) -> bool {
    let mut inside = false;
    for (i, &a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
    }
    inside
}

/// Distance from `p` to the segment `a`–`b`.
fn to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
    p.distance(a + t * (b - a))
}

#[test]
fn each_gear_is_its_outline_and_body_in_few_triangles() {
    // The region a gear should fill: the band between its bore (or housing) and its
    // root circle, and every tooth's outline closed along the root circle (what the
    // earlier tessellation, a radial quad per outline point, filled). On a 240 × 240
    // grid over each gear, a point is in one of the gear's triangles exactly when it
    // is in that region, except within 0.1 % of the root radius of the root circle
    // (the annulus's polygon reaches past it by at most 0.054 %, to close the strip
    // under the teeth's base chords), within 0.5 % of the bore's or housing's radius
    // of that circle (a polygon of 32 or 96 segments: 0.48 %, 0.05 %) and within 1e-6
    // of the root radius of an outline edge (the vertices are f32). The broken tooth (planet 2, tooth 7, p = 0.5) is
    // checked with its cut outline.
    let gs = GearSet::load("yang2017").unwrap();
    let scene = Scene::build(&gs, &[Fault::planet_break(1, 7, 0.5)]);
    let shapes = GearShapes::of(&gs);
    let (sun_root, _) = shapes.sun.root_tip_radii_m();
    let (planet_root, _) = shapes.planet.root_tip_radii_m();
    let cases = [
        (RING, shapes.ring, shapes.housing_radius_m(), 0.0, None),
        (SUN, shapes.sun, 0.3 * sun_root, 0.0, None),
        (
            SUN + 2,
            shapes.planet,
            0.3 * planet_root,
            planet_tooth_angle_rad(&gs, 1, 1),
            Some((7, 0.5)),
        ),
    ];
    for (body, g, inner, first_tooth, broken) in cases {
        let (root, tip) = g.root_tip_radii_m();
        let tris: Vec<[DVec2; 3]> = scene
            .vertices
            .iter()
            .filter(|v| v.body == body)
            .map(|v| DVec2::from(v.pos_m.map(f64::from)))
            .collect::<Vec<_>>()
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        assert!(
            tris.len() <= 36 * g.teeth as usize + 192,
            "body {body}: {} triangles for {} teeth",
            tris.len(),
            g.teeth
        );
        let outlines: Vec<Vec<DVec2>> = (1..=g.teeth)
            .map(|k| {
                let centre = first_tooth + f64::from(k - 1) * TAU / f64::from(g.teeth);
                let cut = broken.filter(|b| b.0 == k).map_or(0.0, |b| b.1);
                let pts: Vec<DVec2> = g.tooth(centre, cut).into_iter().map(DVec2::from).collect();
                let arc = pts.iter().rev().map(|p| root * p.normalize());
                pts.iter().copied().chain(arc).collect()
            })
            .collect();
        let (lo, hi) = (inner.min(root), inner.max(root));
        let extent = 1.02 * inner.max(tip);
        let n = 240;
        let mut checked = [0_u32; 2];
        for i in 0..n {
            for j in 0..n {
                let f = |k: u32| extent * (2.0 * (f64::from(k) + 0.5) / f64::from(n) - 1.0);
                let p = DVec2::new(f(i), f(j));
                let r = p.length();
                if (r / root - 1.0).abs() < 1e-3 || (r / inner - 1.0).abs() < 5e-3 {
                    continue;
                }
                let want = (lo..=hi).contains(&r) || outlines.iter().any(|o| in_polygon(o, p));
                let got = tris.iter().any(|t| in_triangle(t, p));
                if want != got {
                    let edge = outlines
                        .iter()
                        .flat_map(|o| o.windows(2).map(|w| to_segment(p, w[0], w[1])))
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        edge < 1e-6 * root,
                        "body {body}: {p} (r = {r}, root {root}): filled {got}, \
                         should be {want}"
                    );
                }
                checked[usize::from(want)] += 1;
            }
        }
        // Not a trivial pass: both filled and empty points were checked.
        assert!(
            checked[0] > 5000 && checked[1] > 5000,
            "body {body}: {checked:?}"
        );
    }
}
