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
        Ok(Adam { lr, beta1: 0.9, beta2: 0.999, eps: 1e-8, step: 0, vars, m, v })
    }

    /// One update from the loss's gradients. Returns how many variables got a gradient.
    pub fn backward_step(&mut self, loss: &Tensor) -> Result<usize> {
        let grads = loss.backward()?;
        self.step += 1;
        let t = self.step as i32;
        let (c1, c2) = (1.0 - self.beta1.powi(t), 1.0 - self.beta2.powi(t));
        let mut touched = 0;
        for (n, var) in &self.vars {
            let Some(g) = grads.get(var) else { continue };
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
