//! Object names in scripts → scene objects: instance names, categories, the stdlib's aliases
//! and the compound-category rule (`table` finds `kitchen_table`).

use super::ast::Spanned;
use crate::scene::Scene;
use std::collections::{BTreeMap, BTreeSet};

#[derive(Clone, Debug, Default)]
pub struct Aliases {
    map: BTreeMap<String, Vec<String>>,
}

pub enum Resolution {
    /// A category (or alias) with these instances; the caller picks one.
    Category(Vec<usize>),
    /// One instance, named.
    Instance(usize),
    /// A name that fits several instances equally.
    Ambiguous(Vec<usize>),
    Unknown,
}

impl Aliases {
    pub fn add(&mut self, name: &Spanned<String>, members: &[Spanned<String>]) {
        let e = self.map.entry(name.value.to_lowercase()).or_default();
        for m in members {
            let m = m.value.to_lowercase();
            if !e.contains(&m) {
                e.push(m);
            }
        }
    }

    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.map.keys().map(|s| s.as_str())
    }

    /// The categories a word stands for: itself and its aliases, transitively.
    pub fn expand(&self, word: &str) -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        let mut todo = vec![word.to_lowercase()];
        while let Some(w) = todo.pop() {
            if out.insert(w.clone())
                && let Some(ms) = self.map.get(&w)
            {
                todo.extend(ms.iter().cloned());
            }
        }
        out
    }

    pub fn resolve(&self, scene: &Scene, word: &str) -> Resolution {
        if let Some(i) = scene.object(word) {
            return Resolution::Instance(i);
        }
        let lower = word.to_lowercase();
        let by_name: Vec<usize> = (0..scene.objects.len())
            .filter(|&i| scene.objects[i].instance.to_lowercase() == lower)
            .collect();
        match by_name.len() {
            1 => return Resolution::Instance(by_name[0]),
            n if n > 1 => return Resolution::Ambiguous(by_name),
            _ => {}
        }
        let cats = self.expand(word);
        let matching: Vec<usize> = (0..scene.objects.len())
            .filter(|&i| {
                let c = &scene.objects[i].category;
                cats.iter().any(|w| c == w || c.ends_with(&format!("_{w}")))
            })
            .collect();
        if !matching.is_empty() {
            return Resolution::Category(matching);
        }
        // A prefix of instance names (`ChairA_01` for `ChairA_01_003`): fine if it fits one.
        let prefixed: Vec<usize> = (0..scene.objects.len())
            .filter(|&i| scene.objects[i].instance.to_lowercase().starts_with(&lower))
            .collect();
        match prefixed.len() {
            0 => Resolution::Unknown,
            1 => Resolution::Instance(prefixed[0]),
            _ => Resolution::Ambiguous(prefixed),
        }
    }
}
