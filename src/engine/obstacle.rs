//! Tests of the body's points against the scene's blocking geometry, and the easing of a
//! correction over neighbouring frames, shared by the clearance passes (`arms`, `sidestep`).

use crate::nav::Grid;
use glam::Vec3;

/// Whether `p`, and the points `margin` round it horizontally, are all out of geometry.
pub fn point_clear(grid: &Grid, p: Vec3, margin: f32) -> bool {
    const RING: usize = 8;
    !grid.is_inside(p)
        && (0..RING).all(|k| {
            let a = k as f32 * std::f32::consts::TAU / RING as f32;
            !grid.is_inside(p + Vec3::new(a.cos(), 0.0, a.sin()) * margin)
        })
}

/// For each frame, how many frames away the nearest frame the pass may not touch is
/// (`usize::MAX` with none).
pub fn distance_to_untouchable(n: usize, may_touch: &dyn Fn(usize) -> bool) -> Vec<usize> {
    let mut d = vec![usize::MAX; n];
    let mut last = None;
    for f in 0..n {
        if !may_touch(f) {
            last = Some(f);
        }
        if let Some(l) = last {
            d[f] = f - l;
        }
    }
    let mut next = None;
    for f in (0..n).rev() {
        if !may_touch(f) {
            next = Some(f);
        }
        if let Some(x) = next {
            d[f] = d[f].min(x - f);
        }
    }
    d
}

/// Corrections needed at single frames (`needed`, zero where none is), spread so that the
/// motion eases into and out of them: each frame takes the strongest nearby correction,
/// weighted by a cosine fall-off over `ease` frames, faded to nothing towards the frames it
/// may not touch (which keep a zero correction).
pub fn ease_corrections(
    needed: &[Vec3],
    ease: usize,
    may_touch: &dyn Fn(usize) -> bool,
) -> Vec<Vec3> {
    let n = needed.len();
    let ease = ease as isize;
    let weight =
        |d: isize| 0.5 * (1.0 + (std::f32::consts::PI * d as f32 / (ease + 1) as f32).cos());
    let guard = distance_to_untouchable(n, may_touch);
    (0..n)
        .map(|f| {
            if !may_touch(f) {
                return Vec3::ZERO;
            }
            let fade = (guard[f] as f32 / (ease + 1) as f32).min(1.0);
            let mut strongest = Vec3::ZERO;
            for d in -ease..=ease {
                let g = f as isize + d;
                if g < 0 || g >= n as isize {
                    continue;
                }
                let candidate = needed[g as usize] * weight(d);
                if candidate.length() > strongest.length() {
                    strongest = candidate;
                }
            }
            strongest * fade
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_from_the_untouchable_ones_count_both_ways() {
        let touch = [true, true, false, true, true, true];
        let d = distance_to_untouchable(6, &|f| touch[f]);
        assert_eq!(d, vec![2, 1, 0, 1, 2, 3]);
        assert!(distance_to_untouchable(3, &|_| true).iter().all(|&x| x == usize::MAX));
    }

    #[test]
    fn a_correction_eases_in_and_out_and_fades_before_untouchable_frames() {
        let mut needed = vec![Vec3::ZERO; 21];
        needed[10] = Vec3::X;
        let eased = ease_corrections(&needed, 4, &|_| true);
        assert_eq!(eased[10], Vec3::X);
        assert!(eased[8].x > eased[7].x && eased[7].x > eased[6].x && eased[6].x > 0.0);
        assert_eq!(eased[5], Vec3::ZERO);
        assert!((eased[12].x - eased[8].x).abs() < 1e-6);
        let faded = ease_corrections(&needed, 4, &|f| f != 12);
        assert_eq!(faded[12], Vec3::ZERO);
        assert!(faded[11].x < eased[11].x);
    }
}
