//! Adam with its moments kept by name, so a training run can be stopped and resumed exactly
//! (candle-nn's AdamW keeps its state private).

use candle_core::{Result, Tensor, Var};
use std::collections::HashMap;

pub struct Adam {
    pub lr: f64,
    pub beta1: f64,
    pub beta2: f64,
    pub eps: f64,
    pub step: u64,
    /// Gradients whose global norm exceeds this are scaled down to it before the update
    /// (`None`: never). A network fed its own early, poor frames (rollout training) can take a
    /// step that throws its weights far off; clipping bounds each step.
    pub max_grad_norm: Option<f64>,
    /// The global norm of the last step's gradients, before clipping (measured only with
    /// `max_grad_norm`).
    pub last_grad_norm: f64,
    vars: Vec<(String, Var)>,
    m: HashMap<String, Tensor>,
    v: HashMap<String, Tensor>,
}

impl Adam {
    pub fn new(mut vars: Vec<(String, Var)>, lr: f64) -> Result<Adam> {
        vars.sort_by(|a, b| a.0.cmp(&b.0));
        let mut m = HashMap::new();
        let mut v = HashMap::new();
        for (n, var) in &vars {
            m.insert(n.clone(), var.as_tensor().zeros_like()?);
            v.insert(n.clone(), var.as_tensor().zeros_like()?);
        }
        Ok(Adam {
            lr,
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            step: 0,
            max_grad_norm: None,
            last_grad_norm: 0.0,
            vars,
            m,
            v,
        })
    }

    /// One update from the loss's gradients. Returns how many variables got a gradient.
    pub fn backward_step(&mut self, loss: &Tensor) -> Result<usize> {
        let grads = loss.backward()?;
        self.step += 1;
        let t = self.step as i32;
        let (c1, c2) = (1.0 - self.beta1.powi(t), 1.0 - self.beta2.powi(t));
        let mut touched = 0;
        if self.max_grad_norm.is_some() {
            let mut sum_sq = 0.0f64;
            for (_, var) in &self.vars {
                if let Some(g) = grads.get(var) {
                    sum_sq += g.sqr()?.sum_all()?.to_scalar::<f32>()? as f64;
                }
            }
            self.last_grad_norm = sum_sq.sqrt();
        }
        let scale = match self.max_grad_norm {
            Some(max) if self.last_grad_norm > max => max / self.last_grad_norm,
            _ => 1.0,
        };
        for (n, var) in &self.vars {
            let Some(g) = grads.get(var) else { continue };
            let scaled;
            let g = if scale < 1.0 {
                scaled = (g * scale)?;
                &scaled
            } else {
                g
            };
            touched += 1;
            let m = ((&self.m[n] * self.beta1)? + (g * (1.0 - self.beta1))?)?;
            let v = ((&self.v[n] * self.beta2)? + (g.sqr()? * (1.0 - self.beta2))?)?;
            let update = ((&m / c1)? / ((&v / c2)?.sqrt()? + self.eps)?)?;
            var.set(&(var.as_tensor() - (update * self.lr)?)?)?;
            self.m.insert(n.clone(), m);
            self.v.insert(n.clone(), v);
        }
        Ok(touched)
    }

    pub fn state(&self) -> HashMap<String, Tensor> {
        let mut s = HashMap::new();
        for (n, t) in &self.m {
            s.insert(format!("m.{n}"), t.clone());
        }
        for (n, t) in &self.v {
            s.insert(format!("v.{n}"), t.clone());
        }
        s
    }

    pub fn load_state(&mut self, s: &HashMap<String, Tensor>, step: u64) {
        for (n, _) in &self.vars {
            if let (Some(m), Some(v)) = (s.get(&format!("m.{n}")), s.get(&format!("v.{n}"))) {
                self.m.insert(n.clone(), m.clone());
                self.v.insert(n.clone(), v.clone());
            }
        }
        self.step = step;
    }

    pub fn var_count(&self) -> usize {
        self.vars.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::Device;

    #[test]
    fn clipping_measures_the_global_norm_and_bounds_a_step_relative_to_the_last() {
        let d = Device::Cpu;
        let (x, y) = (Var::new(&[0f32], &d).unwrap(), Var::new(&[0f32], &d).unwrap());
        let mut adam =
            Adam::new(vec![("x".into(), x.clone()), ("y".into(), y.clone())], 0.1).unwrap();
        adam.max_grad_norm = Some(1.0);
        // d/dx = 3, d/dy = 4: norm 5.
        let loss = ((x.as_tensor() * 3.0).unwrap() + (y.as_tensor() * 4.0).unwrap())
            .unwrap()
            .sum_all()
            .unwrap();
        adam.backward_step(&loss).unwrap();
        assert!((adam.last_grad_norm - 5.0).abs() < 1e-5, "{}", adam.last_grad_norm);
        // A step whose gradient is 1,000 times larger moves no further than a clipped one: the
        // second moment has seen gradients of norm 1 only.
        let before = x.as_tensor().to_vec1::<f32>().unwrap()[0];
        let loss = (x.as_tensor() * 3000.0).unwrap().sum_all().unwrap();
        adam.backward_step(&loss).unwrap();
        let moved = (x.as_tensor().to_vec1::<f32>().unwrap()[0] - before).abs();
        assert!(moved < 0.2, "moved {moved}");
    }
}
