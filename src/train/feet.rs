//! Foot terms of WalkNet's and TransNet's losses: where the feet are, and that a planted foot
//! stays put.
//!
//! The feature loss judges rotations joint by joint, so small errors in the hip, knee and ankle
//! add up at the toe: the raw network's toes slide while the data's are planted, and skim the
//! floor while they swing (toe-tip skate 2.1 cm/frame raw against the data's 0.07). So
//! the predicted frames go through forward kinematics and two terms judge the four foot joints
//! (ankles, toes) in metres:
//!
//! - **position**: squared distance to the data's foot joints, weighted towards the near future
//!   as the feature loss is (stride-1 generation keeps the first frame);
//! - **contact**: where the data's foot joint moves under [`PLANTED_STEP`] a frame, the
//!   predicted joint's squared horizontal step from the frame before, the first predicted frame
//!   measured from the last input frame: the step the engine actually shows.
//!
//! For TransNet ([`FootLoss::masked_terms`]) the same two terms cover the infilled frames, and
//! the steps into and out of them from the given frames.

use crate::body::Skeleton;
use crate::motion::features::FEATURES;
use crate::nets::fk::Fk;
use candle_core::{D, DType, Device, Result, Tensor};

/// Ankles and toes.
pub const FOOT_JOINTS: [u32; 4] = [7, 8, 10, 11];

/// A foot joint that moves less than this per frame in the data is planted (0.3 m/s).
pub const PLANTED_STEP: f32 = 0.01;

pub struct FootLoss {
    fk: Fk,
    mean: Tensor,
    std: Tensor,
    joints: Tensor,
    /// `[1, K, 1, 1]`: per-frame weights with mean 1, as the feature loss's.
    frame_weights: Tensor,
}

/// The two terms, each a scalar tensor in m².
pub struct FootTerms {
    pub position: Tensor,
    pub contact: Tensor,
}

impl FootLoss {
    pub fn new(mean: &[f32], std: &[f32], frames: usize, device: &Device) -> Result<FootLoss> {
        let w: Vec<f32> = (0..frames).map(|t| 1.0 + 4.0 * (-(t as f32) / 6.0).exp()).collect();
        let m = w.iter().sum::<f32>() / frames as f32;
        Ok(FootLoss {
            fk: Fk::new(Skeleton::get(), device)?,
            mean: Tensor::from_slice(mean, FEATURES, device)?,
            std: Tensor::from_slice(std, FEATURES, device)?,
            joints: Tensor::from_slice(&FOOT_JOINTS, FOOT_JOINTS.len(), device)?,
            frame_weights: Tensor::from_vec(
                w.into_iter().map(|x| x / m).collect::<Vec<_>>(),
                (1, frames, 1, 1),
                device,
            )?,
        })
    }

    /// The foot joints `[b, t, 4, 3]` (metres, canonical frame) of normalized frames `[b, t, 219]`.
    pub fn feet(&self, normalized: &Tensor) -> Result<Tensor> {
        let (b, t, _) = normalized.dims3()?;
        let f = normalized
            .broadcast_mul(&self.std)?
            .broadcast_add(&self.mean)?
            .reshape((b * t, FEATURES))?;
        let root = f.narrow(1, 0, 3)?;
        let root_rotation = f.narrow(1, 3, 9)?.reshape((b * t, 3, 3))?;
        let local = f.narrow(1, 12, FEATURES - 12)?.reshape((b * t, (FEATURES - 12) / 9, 3, 3))?;
        let p = self.fk.positions(&root_rotation, &root, &local)?;
        p.index_select(&self.joints, 1)?.reshape((b, t, FOOT_JOINTS.len(), 3))
    }

    /// Both terms for a prediction `[b, K, 219]` of the frames after `before` (frames whose
    /// last is the one the first prediction follows), against `target`.
    pub fn terms(
        &self,
        before: &Tensor,
        prediction: &Tensor,
        target: &Tensor,
    ) -> Result<FootTerms> {
        let k = prediction.dim(1)?;
        let last = self.feet(&before.narrow(1, before.dim(1)? - 1, 1)?)?;
        let (predicted, truth) = (self.feet(prediction)?, self.feet(target)?.detach());
        let position = (&predicted - &truth)?
            .sqr()?
            .sum(D::Minus1)?
            .unsqueeze(3)?
            .broadcast_mul(&self.frame_weights)?
            .mean_all()?;
        let before = Tensor::cat(&[last.clone(), predicted.narrow(1, 0, k - 1)?], 1)?;
        let true_before = Tensor::cat(&[last.detach(), truth.narrow(1, 0, k - 1)?], 1)?;
        let planted = horizontal_sq(&(&truth - &true_before)?)?
            .lt(PLANTED_STEP * PLANTED_STEP)?
            .to_dtype(DType::F32)?;
        let slide = horizontal_sq(&(&predicted - &before)?)?;
        let count = (planted.sum_all()? + 1.0)?;
        let contact = (slide * &planted)?.sum_all()?.div(&count)?;
        Ok(FootTerms { position, contact })
    }

    /// Both terms for an infilling: `prediction` `[b, M, 219]` of the frames `mask` (`[1, M, 1]`,
    /// 1 on infilled frames) marks, the others given as in `target`. Position is judged on the
    /// infilled frames; a step counts when either of its frames is infilled, so the steps into
    /// and out of the given frames are judged too.
    pub fn masked_terms(
        &self,
        prediction: &Tensor,
        target: &Tensor,
        mask: &Tensor,
    ) -> Result<FootTerms> {
        let (b, m, _) = prediction.dims3()?;
        let shown =
            (prediction.broadcast_mul(mask)? + target.broadcast_mul(&mask.affine(-1.0, 1.0)?)?)?;
        let (predicted, truth) = (self.feet(&shown)?, self.feet(target)?.detach());
        let frames = mask.unsqueeze(3)?;
        let joints = FOOT_JOINTS.len() as f64;
        let infilled = (mask.sum_all()?.to_scalar::<f32>()? as f64 * b as f64 * joints).max(1.0);
        let position = ((&predicted - &truth)?
            .sqr()?
            .sum(D::Minus1)?
            .unsqueeze(3)?
            .broadcast_mul(&frames)?
            .sum_all()?
            / infilled)?;
        let horizontal =
            |p: &Tensor| horizontal_sq(&(p.narrow(1, 1, m - 1)? - p.narrow(1, 0, m - 1)?)?);
        let involved = frames.narrow(1, 1, m - 1)?.maximum(&frames.narrow(1, 0, m - 1)?)?;
        let planted = horizontal(&truth)?
            .lt(PLANTED_STEP * PLANTED_STEP)?
            .to_dtype(DType::F32)?
            .broadcast_mul(&involved)?;
        let count = (planted.sum_all()? + 1.0)?;
        let contact = (horizontal(&predicted)? * &planted)?.sum_all()?.div(&count)?;
        Ok(FootTerms { position, contact })
    }
}

/// Squared horizontal length `[b, t, j, 1]` of steps `[b, t, j, 3]` (Y is up).
fn horizontal_sq(step: &Tensor) -> Result<Tensor> {
    step.narrow(3, 0, 1)?.sqr()? + step.narrow(3, 2, 1)?.sqr()?
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::features::encode_frame;
    use glam::{Quat, Vec3};

    fn frames(roots: &[Vec3]) -> Tensor {
        let data: Vec<f32> = roots
            .iter()
            .flat_map(|r| encode_frame(*r, &[Quat::IDENTITY; crate::body::JOINTS]))
            .collect();
        Tensor::from_vec(data, (1, roots.len(), FEATURES), &Device::Cpu).unwrap()
    }

    fn loss(k: usize) -> FootLoss {
        FootLoss::new(&[0.0; FEATURES], &[1.0; FEATURES], k, &Device::Cpu).unwrap()
    }

    #[test]
    fn the_feet_are_where_forward_kinematics_puts_them() {
        let root = Vec3::new(0.3, 0.9, -1.0);
        let feet = loss(1)
            .feet(&frames(&[root]))
            .unwrap()
            .flatten_all()
            .unwrap()
            .to_vec1::<f32>()
            .unwrap();
        let p = Skeleton::get().fk(root, &[Quat::IDENTITY; crate::body::JOINTS]).positions;
        for (i, &j) in FOOT_JOINTS.iter().enumerate() {
            let got = Vec3::from_slice(&feet[3 * i..3 * i + 3]);
            assert!(
                got.distance(p[j as usize]) < 1e-5,
                "joint {j}: {got} against {}",
                p[j as usize]
            );
        }
    }

    #[test]
    fn a_prediction_that_slides_planted_feet_costs_contact_and_one_that_keeps_them_costs_nothing() {
        let still = [Vec3::new(0.0, 0.9, 0.0); 3];
        let input = frames(&still[..1]);
        let truth = frames(&still[1..]);
        let l = loss(2);
        let same = l.terms(&input, &truth, &truth).unwrap();
        assert_eq!(same.contact.to_scalar::<f32>().unwrap(), 0.0);
        assert_eq!(same.position.to_scalar::<f32>().unwrap(), 0.0);
        // The body glides 5 cm a frame while the data stands: every foot joint slides.
        let sliding = frames(&[Vec3::new(0.0, 0.9, 0.05), Vec3::new(0.0, 0.9, 0.10)]);
        let t = l.terms(&input, &sliding, &truth).unwrap();
        let contact = t.contact.to_scalar::<f32>().unwrap();
        // 8 planted joint-frames of 0.05² each, over 8 + 1.
        assert!((contact - 8.0 * 0.0025 / 9.0).abs() < 1e-6, "{contact}");
        assert!(t.position.to_scalar::<f32>().unwrap() > 0.0);
    }

    #[test]
    fn an_infilling_is_judged_on_its_infilled_frames_and_the_steps_into_and_out_of_them() {
        let still = frames(&[Vec3::new(0.0, 0.9, 0.0); 4]);
        let mask = Tensor::from_vec(vec![0.0f32, 1.0, 1.0, 0.0], (1, 4, 1), &Device::Cpu).unwrap();
        let l = loss(4);
        let same = l.masked_terms(&still, &still, &mask).unwrap();
        assert_eq!(same.contact.to_scalar::<f32>().unwrap(), 0.0);
        // The prediction glides 5 cm on the infilled frames and is far off on the given ones,
        // which the given frames replace.
        let off = frames(&[
            Vec3::new(3.0, 0.9, 0.0),
            Vec3::new(0.0, 0.9, 0.05),
            Vec3::new(0.0, 0.9, 0.10),
            Vec3::new(3.0, 0.9, 0.0),
        ]);
        let t = l.masked_terms(&off, &still, &mask).unwrap();
        // Steps 0→1, 1→2, 2→3 of 0.05, 0.05, 0.10 m for each of the 4 joints, over 12 + 1.
        let contact = t.contact.to_scalar::<f32>().unwrap();
        let want = 4.0 * (0.0025 + 0.0025 + 0.01) / 13.0;
        assert!((contact - want).abs() < 1e-5, "{contact} against {want}");
        // Positions: 0.05² and 0.10² over the two infilled frames.
        let position = t.position.to_scalar::<f32>().unwrap();
        assert!((position - (0.0025 + 0.01) / 2.0).abs() < 1e-5, "{position}");
    }

    #[test]
    fn a_foot_that_moves_in_the_data_is_not_held_to_contact() {
        let input = frames(&[Vec3::new(0.0, 0.9, 0.0)]);
        let walking = frames(&[Vec3::new(0.0, 0.9, 0.05), Vec3::new(0.0, 0.9, 0.10)]);
        let t = loss(2).terms(&input, &walking, &walking).unwrap();
        assert_eq!(t.contact.to_scalar::<f32>().unwrap(), 0.0);
    }
}
