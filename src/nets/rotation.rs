//! Rotations as tensors, differentiable: the 6D encoding (two matrix columns, Zhou et al. 2019)
//! turned into matrices by Gram–Schmidt, and matrices about the axes from angles. Used where
//! gradients flow through rotations (the pose prior's decoder, inverse kinematics).

use candle_core::{D, Result, Tensor};

fn normalize(v: &Tensor) -> Result<Tensor> {
    v.broadcast_div(&(v.sqr()?.sum_keepdim(D::Minus1)? + 1e-8)?.sqrt()?)
}

fn component(v: &Tensor, i: usize) -> Result<Tensor> {
    v.narrow(D::Minus1, i, 1)
}

/// Cross product over the last dimension (size 3).
pub fn cross(a: &Tensor, b: &Tensor) -> Result<Tensor> {
    let (a0, a1, a2) = (component(a, 0)?, component(a, 1)?, component(a, 2)?);
    let (b0, b1, b2) = (component(b, 0)?, component(b, 1)?, component(b, 2)?);
    Tensor::cat(
        &[
            ((&a1 * &b2)? - (&a2 * &b1)?)?,
            ((&a2 * &b0)? - (&a0 * &b2)?)?,
            ((&a0 * &b1)? - (&a1 * &b0)?)?,
        ],
        D::Minus1,
    )
}

/// `[..., 6]` (first column, second column) → `[..., 3, 3]` rotation matrices, column `k` of
/// the result being `[..., :, k]`.
pub fn matrices_from_6d(x: &Tensor) -> Result<Tensor> {
    let a = x.narrow(D::Minus1, 0, 3)?;
    let b = x.narrow(D::Minus1, 3, 3)?;
    let c0 = normalize(&a)?;
    let c1 = normalize(&(&b - c0.broadcast_mul(&(&c0 * &b)?.sum_keepdim(D::Minus1)?)?)?)?;
    let c2 = cross(&c0, &c1)?;
    Tensor::stack(&[c0, c1, c2], D::Minus1)
}

/// Rotation matrices `[n, 3, 3]` about one axis (0 = X, 1 = Y, 2 = Z) by angles `[n]`.
pub fn about_axis(angle: &Tensor, axis: usize) -> Result<Tensor> {
    let n = angle.dims1()?;
    let (c, s) = (angle.cos()?, angle.sin()?);
    let one = Tensor::ones(n, angle.dtype(), angle.device())?;
    let zero = Tensor::zeros(n, angle.dtype(), angle.device())?;
    let ns = s.neg()?;
    // Row-major entries.
    let rows = match axis {
        0 => [&one, &zero, &zero, &zero, &c, &ns, &zero, &s, &c],
        1 => [&c, &zero, &s, &zero, &one, &zero, &ns, &zero, &c],
        _ => [&c, &ns, &zero, &s, &c, &zero, &zero, &zero, &one],
    };
    Tensor::stack(&rows, 1)?.reshape((n, 3, 3))
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::Device;
    use glam::{Mat3, Quat, Vec3};

    #[test]
    fn the_6d_of_a_rotation_gives_back_its_matrix() {
        let q = Quat::from_euler(glam::EulerRot::YXZ, 0.7, -0.4, 1.2);
        let m = Mat3::from_quat(q);
        // Scaled and skewed columns still give the rotation.
        let a = m.x_axis * 2.0;
        let b = m.y_axis + m.x_axis * 0.3;
        let x =
            Tensor::from_vec([a.to_array(), b.to_array()].concat(), (1, 6), &Device::Cpu).unwrap();
        let r: Vec<Vec<Vec<f32>>> = matrices_from_6d(&x).unwrap().to_vec3().unwrap();
        for (k, col) in [m.x_axis, m.y_axis, m.z_axis].iter().enumerate() {
            let got = Vec3::new(r[0][0][k], r[0][1][k], r[0][2][k]);
            assert!(got.distance(*col) < 1e-5, "column {k}: {got} vs {col}");
        }
    }

    #[test]
    fn axis_rotations_match_glam() {
        let angles = Tensor::new(&[0.3f32, -1.1], &Device::Cpu).unwrap();
        for (axis, f) in [
            (0, Mat3::from_rotation_x as fn(f32) -> Mat3),
            (1, Mat3::from_rotation_y),
            (2, Mat3::from_rotation_z),
        ] {
            let r: Vec<Vec<Vec<f32>>> = about_axis(&angles, axis).unwrap().to_vec3().unwrap();
            for (i, a) in [0.3f32, -1.1].iter().enumerate() {
                let m = f(*a);
                for row in 0..3 {
                    for col in 0..3 {
                        assert!((r[i][row][col] - m.col(col)[row]).abs() < 1e-6);
                    }
                }
            }
        }
    }
}
