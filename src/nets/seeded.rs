//! Fresh weights drawn from a seed. candle's CPU device cannot be seeded (`Device::set_seed`
//! fails on it), so a `VarMap` initializes from the thread's generator and two runs of the
//! same training start from different weights. Tests that check a loss falls then pass or
//! fail by chance, and a researcher cannot repeat a run. [`var_builder`] initializes every
//! variable of a `VarMap` from `(seed, name)` instead, so a network's weights do not depend
//! on the order its layers are built in either.

use candle_core::{DType, Device, Result, Shape, Tensor, Var};
use candle_nn::var_builder::SimpleBackend;
use candle_nn::{Init, VarBuilder, VarMap};

/// xorshift64: the random source of initialization and of the training loops.
#[derive(Clone, Copy, Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// Seeded by the run's seed and the step it starts at.
    pub fn at_step(seed: u64, step: u64) -> Rng {
        Rng(seed.max(1) ^ (step.wrapping_mul(0x9E37_79B9_7F4A_7C15)).max(1))
    }

    /// Seeded by a seed and a name (FNV-1a of the name, mixed with the seed).
    pub fn named(seed: u64, name: &str) -> Rng {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in name.bytes() {
            h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
        }
        let mut r = Rng::at_step(seed, h);
        // A few draws to spread names that differ in one letter.
        for _ in 0..4 {
            r.next_u64();
        }
        r
    }

    pub fn next_u64(&mut self) -> u64 {
        let r = &mut self.0;
        *r ^= *r << 13;
        *r ^= *r >> 7;
        *r ^= *r << 17;
        *r
    }

    /// Uniform in `0..n` (`n` ≥ 1).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }

    /// Uniform in (0, 1].
    pub fn unit(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f32 {
        let (a, b) = (self.unit(), self.unit());
        ((-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()) as f32
    }
}

/// A `VarBuilder` over `varmap` whose new variables are drawn from `seed` and their names,
/// with the distribution each layer asks for (the same `Init` candle would use).
pub fn var_builder(varmap: &VarMap, seed: u64, device: &Device) -> VarBuilder<'static> {
    VarBuilder::from_backend(
        Box::new(Seeded { varmap: varmap.clone(), seed }),
        DType::F32,
        device.clone(),
    )
}

struct Seeded {
    varmap: VarMap,
    seed: u64,
}

/// `n` values of `init` for a tensor of `shape`, drawn from `rng`.
fn draw(init: Init, shape: &Shape, rng: &mut Rng) -> Vec<f32> {
    let n = shape.elem_count();
    let uniform = |rng: &mut Rng, lo: f64, up: f64| {
        (0..n).map(|_| (lo + (up - lo) * rng.unit()) as f32).collect()
    };
    let normal = |rng: &mut Rng, mean: f64, stdev: f64| {
        (0..n).map(|_| (mean + stdev * rng.normal() as f64) as f32).collect()
    };
    match init {
        Init::Const(c) => vec![c as f32; n],
        Init::Uniform { lo, up } => uniform(rng, lo, up),
        Init::Randn { mean, stdev } => normal(rng, mean, stdev),
        Init::Kaiming { dist, fan, non_linearity } => {
            let std = non_linearity.gain() / (fan.for_shape(shape) as f64).sqrt();
            match dist {
                candle_nn::init::NormalOrUniform::Uniform => {
                    uniform(rng, -(3f64.sqrt()) * std, 3f64.sqrt() * std)
                }
                candle_nn::init::NormalOrUniform::Normal => normal(rng, 0.0, std),
            }
        }
    }
}

impl SimpleBackend for Seeded {
    fn get(
        &self,
        shape: Shape,
        name: &str,
        init: Init,
        dtype: DType,
        device: &Device,
    ) -> Result<Tensor> {
        let mut data = self.varmap.data().lock().unwrap();
        if let Some(var) = data.get(name) {
            let t = var.as_tensor();
            if t.shape() != &shape {
                candle_core::bail!("shape mismatch for {name}: {:?} is not {:?}", t.shape(), shape);
            }
            return Ok(t.clone());
        }
        let values = draw(init, &shape, &mut Rng::named(self.seed, name));
        let var = Var::from_tensor(&Tensor::from_vec(values, shape, device)?.to_dtype(dtype)?)?;
        let t = var.as_tensor().clone();
        data.insert(name.to_string(), var);
        Ok(t)
    }

    fn get_unchecked(&self, name: &str, _dtype: DType, _device: &Device) -> Result<Tensor> {
        candle_core::bail!("{name}: a seeded VarMap creates variables with a shape, not without")
    }

    fn contains_tensor(&self, name: &str) -> bool {
        self.varmap.data().lock().unwrap().contains_key(name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_seed_gives_the_same_weights_and_another_seed_other_weights() {
        let weights = |seed| {
            let varmap = VarMap::new();
            let layer =
                candle_nn::linear(8, 4, var_builder(&varmap, seed, &Device::Cpu).pp("proj"))
                    .unwrap();
            layer.weight().flatten_all().unwrap().to_vec1::<f32>().unwrap()
        };
        assert_eq!(weights(5), weights(5));
        assert_ne!(weights(5), weights(6));
    }

    #[test]
    fn a_linear_layer_gets_candles_distributions() {
        let varmap = VarMap::new();
        let layer =
            candle_nn::linear(64, 512, var_builder(&varmap, 1, &Device::Cpu).pp("w")).unwrap();
        // Weights: Kaiming normal, ReLU gain √2, fan-in 64 → standard deviation √2/8.
        let w = layer.weight().flatten_all().unwrap().to_vec1::<f32>().unwrap();
        let mean = w.iter().sum::<f32>() / w.len() as f32;
        let std = (w.iter().map(|x| (x - mean).powi(2)).sum::<f32>() / w.len() as f32).sqrt();
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((std / (2f32.sqrt() / 8.0) - 1.0).abs() < 0.03, "std {std}");
        // Bias: uniform within ±1/√fan-in.
        let b = layer.bias().unwrap().to_vec1::<f32>().unwrap();
        assert!(b.iter().all(|x| x.abs() <= 0.125) && b.iter().any(|x| x.abs() > 0.1));
        assert_eq!(varmap.all_vars().len(), 2, "weight and bias are trainable variables");
    }
}
