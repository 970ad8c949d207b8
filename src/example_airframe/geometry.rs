//! Outer mould line of the example fuselage and its frame stations.
//!
//! Basic frame: $x$ aft from the nose (m), $y$ to starboard (m), $z$ up from the lowest
//! point of the cabin (m). A cross-section at station $x$ is a superellipse of half-width
//! $a(x)$, half-height $b(x)$, centre height $z_c(x)$ and exponent $p(x)$; the point at
//! angle $\theta$ (from the $+y$ axis towards $+z$) is
//!
//! $$ y = a \,\mathrm{sgn}(\cos\theta)\,|\cos\theta|^{2/p}, \qquad
//!    z = z_c + b \,\mathrm{sgn}(\sin\theta)\,|\sin\theta|^{2/p}. $$
//!
//! | region     | $x$ (m)    | $a$ (m)       | $b$ (m)       | $z_c$ (m)     | $p$       |
//! |------------|------------|---------------|---------------|---------------|-----------|
//! | nose       | 0 – 1.0    | $1.0\,s(x)$   | $0.9\,s(x)$   | 0.9           | 2.6       |
//! | cabin      | 1.0 – 5.0  | 1.0           | 0.9           | 0.9           | 2.6       |
//! | aft taper  | 5.0 – 6.5  | 1.0 → 0.42    | 0.9 → 0.42    | 0.9 → 1.38    | 2.6 → 2.0 |
//! | tail boom  | 6.5 – 12.0 | $r$: 0.42 → 0.20 | $r$        | $1.8 - r$     | 2.0       |
//!
//! with $s(x) = 0.6 + 0.4 \sin(\pi x / 2)$ in the nose and the taper blended by the
//! smoothstep $w = 3t^2 - 2t^3$, $t = (x - 5)/1.5$; the boom radius is linear in $x$ and its
//! top line stays at $z = 1.8$ m, the cabin roof height.
//!
//! Frames are 0.5 m apart from $x = 0$ to $6.5$ m (14 frames) and 0.55 m apart in the boom
//! (10 more, the last at $x = 12$ m). Ring angles are multiples of $360°/n$ with $n$ a
//! multiple of 24, so the landmarks below sit exactly on grids for every mesh density.

use std::f64::consts::PI;

/// Frame pitch from the nose to the boom joint (m).
pub(crate) const CABIN_FRAME_PITCH_M: f64 = 0.5;
/// Number of frame bays from the nose to the boom joint.
pub(crate) const N_CABIN_BAYS: usize = 13;
/// Frame pitch in the tail boom (m).
pub(crate) const BOOM_FRAME_PITCH_M: f64 = 0.55;
/// Number of frame bays in the tail boom.
pub(crate) const N_BOOM_BAYS: usize = 10;
/// Station of the boom joint, where the ring halves its node count (m).
pub(crate) const X_BOOM_JOINT_M: f64 = CABIN_FRAME_PITCH_M * N_CABIN_BAYS as f64;
/// Cabin floor extent along $x$: frames 2 to 10 (m).
pub(crate) const FLOOR_FIRST_FRAME: usize = 2;
/// Last frame carrying the floor.
pub(crate) const FLOOR_LAST_FRAME: usize = 10;
/// Ring angle of the floor edges below the centre line (rad): the floor meets the skin at
/// $\theta = -30°$ (starboard) and $210°$ (port).
pub(crate) const FLOOR_EDGE_THETA_RAD: f64 = -PI / 6.0;
/// Ring angle of the strut lower attachments (rad): $60°$ (starboard) and $120°$ (port).
pub(crate) const STRUT_THETA_RAD: f64 = PI / 3.0;
/// Roof height of the cabin centre line (m).
pub(crate) const ROOF_Z_M: f64 = 1.8;

/// One superellipse cross-section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Section {
    pub half_width_m: f64,
    pub half_height_m: f64,
    pub centre_z_m: f64,
    pub exponent_nd: f64,
}

/// Cross-section at station `x_m` (clamped to the fuselage length).
pub(crate) fn section(x_m: f64) -> Section {
    let x = x_m.clamp(0.0, total_length_m());
    if x <= 1.0 {
        let s = 0.6 + 0.4 * (0.5 * PI * x).sin();
        Section { half_width_m: 1.0 * s, half_height_m: 0.9 * s, centre_z_m: 0.9, exponent_nd: 2.6 }
    } else if x <= 5.0 {
        Section { half_width_m: 1.0, half_height_m: 0.9, centre_z_m: 0.9, exponent_nd: 2.6 }
    } else if x <= X_BOOM_JOINT_M {
        let t = (x - 5.0) / (X_BOOM_JOINT_M - 5.0);
        let w = t * t * (3.0 - 2.0 * t);
        Section {
            half_width_m: 1.0 + (0.42 - 1.0) * w,
            half_height_m: 0.9 + (0.42 - 0.9) * w,
            centre_z_m: 0.9 + (1.38 - 0.9) * w,
            exponent_nd: 2.6 + (2.0 - 2.6) * w,
        }
    } else {
        let t = (x - X_BOOM_JOINT_M) / (total_length_m() - X_BOOM_JOINT_M);
        let r = 0.42 + (0.20 - 0.42) * t;
        Section { half_width_m: r, half_height_m: r, centre_z_m: ROOF_Z_M - r, exponent_nd: 2.0 }
    }
}

/// Overall length, nose to the last boom frame (m).
pub(crate) fn total_length_m() -> f64 {
    X_BOOM_JOINT_M + BOOM_FRAME_PITCH_M * N_BOOM_BAYS as f64
}

/// Station of frame `i` (0 = nose, `N_CABIN_BAYS` = boom joint, last = boom end) (m).
pub(crate) fn frame_x_m(i: usize) -> f64 {
    if i <= N_CABIN_BAYS {
        CABIN_FRAME_PITCH_M * i as f64
    } else {
        X_BOOM_JOINT_M + BOOM_FRAME_PITCH_M * (i - N_CABIN_BAYS) as f64
    }
}

/// Number of frames (nose to boom end).
pub(crate) const N_FRAMES: usize = N_CABIN_BAYS + N_BOOM_BAYS + 1;

/// Angle of ring node `j` of `n` (rad): node 0 at the bottom centre line, increasing
/// towards starboard, node `n/4` on the starboard side, `n/2` on the roof.
pub(crate) fn ring_theta_rad(j: usize, n: usize) -> f64 {
    -0.5 * PI + 2.0 * PI * j as f64 / n as f64
}

fn signed_pow(v: f64, e: f64) -> f64 {
    v.signum() * v.abs().powf(e)
}

/// Point of `section` at ring angle `theta_rad`: (y, z) in m.
pub(crate) fn ring_point(section: &Section, theta_rad: f64) -> (f64, f64) {
    let e = 2.0 / section.exponent_nd;
    let (s, c) = theta_rad.sin_cos();
    // exact zeros at the landmarks (cos 90° is 6e-17 in floating point)
    let c = if c.abs() < 1e-12 { 0.0 } else { c };
    let s = if s.abs() < 1e-12 { 0.0 } else { s };
    (section.half_width_m * signed_pow(c, e), section.centre_z_m + section.half_height_m * signed_pow(s, e))
}

/// Perimeter of `section` approximated by a polygon of `n` sides (m).
pub(crate) fn perimeter_m(section: &Section, n: usize) -> f64 {
    (0..n)
        .map(|j| {
            let (y0, z0) = ring_point(section, ring_theta_rad(j, n));
            let (y1, z1) = ring_point(section, ring_theta_rad(j + 1, n));
            (y1 - y0).hypot(z1 - z0)
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cabin_section_spans_about_two_by_one_point_eight_metres() {
        let s = section(3.0);
        let (y, _) = ring_point(&s, 0.0);
        let (_, z_top) = ring_point(&s, 0.5 * PI);
        let (_, z_bottom) = ring_point(&s, -0.5 * PI);
        assert!((y - 1.0).abs() < 1e-12);
        assert!((z_top - ROOF_Z_M).abs() < 1e-12);
        assert!(z_bottom.abs() < 1e-12);
    }

    #[test]
    fn section_is_continuous_at_region_boundaries() {
        for x in [1.0, 5.0, X_BOOM_JOINT_M] {
            let a = section(x - 1e-9);
            let b = section(x + 1e-9);
            assert!((a.half_width_m - b.half_width_m).abs() < 1e-6, "x = {x}");
            assert!((a.half_height_m - b.half_height_m).abs() < 1e-6, "x = {x}");
            assert!((a.centre_z_m - b.centre_z_m).abs() < 1e-6, "x = {x}");
        }
    }

    #[test]
    fn boom_top_line_is_at_roof_height() {
        for x in [7.0, 9.0, 12.0] {
            let (_, z) = ring_point(&section(x), 0.5 * PI);
            assert!((z - ROOF_Z_M).abs() < 1e-12);
        }
    }

    #[test]
    fn frames_end_at_twelve_metres() {
        assert!((frame_x_m(N_FRAMES - 1) - 12.0).abs() < 1e-12);
        assert!((frame_x_m(N_CABIN_BAYS) - X_BOOM_JOINT_M).abs() < 1e-12);
    }

    #[test]
    fn circle_perimeter_converges() {
        let s = Section { half_width_m: 1.0, half_height_m: 1.0, centre_z_m: 0.0, exponent_nd: 2.0 };
        assert!((perimeter_m(&s, 2000) - 2.0 * PI).abs() < 1e-5);
    }
}
