//! Scoring a language module: accuracy, exact match per annotation, confusion per class.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::model::LanguageModel;
use crate::examples::{Example, Module as LangModule};

/// Accuracy of a model on examples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvalReport {
    pub module: LangModule,
    pub split: String,
    pub examples: usize,
    /// Share of examples classified right, percent.
    pub accuracy: f64,
    /// Share of annotations whose every example is right, percent.
    pub exact_match: f64,
    /// Per class: examples, right, and the class most often predicted instead.
    pub confusion: BTreeMap<String, ClassStats>,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClassStats {
    pub examples: usize,
    pub correct: usize,
    pub most_confused_with: Option<String>,
}

/// Scores `model` on `examples` of `split`.
pub fn evaluate(model: &LanguageModel, examples: &[Example], split: &str) -> EvalReport {
    let texts: Vec<String> = examples.iter().map(|e| e.text.clone()).collect();
    let predicted = model.predict(&texts);
    let mut confusion: BTreeMap<String, ClassStats> = BTreeMap::new();
    let mut wrong_as: BTreeMap<(String, String), usize> = BTreeMap::new();
    let mut groups: BTreeMap<usize, bool> = BTreeMap::new();
    for (e, p) in examples.iter().zip(&predicted) {
        let s = confusion.entry(e.label.clone()).or_default();
        s.examples += 1;
        let ok = *p == e.label;
        s.correct += usize::from(ok);
        if !ok {
            *wrong_as.entry((e.label.clone(), p.clone())).or_default() += 1;
        }
        *groups.entry(e.group).or_insert(true) &= ok;
    }
    for (label, s) in confusion.iter_mut() {
        s.most_confused_with = wrong_as
            .iter()
            .filter(|((l, _), _)| l == label)
            .max_by_key(|(_, n)| **n)
            .map(|((_, p), _)| p.clone());
    }
    let right = examples
        .iter()
        .zip(&predicted)
        .filter(|(e, p)| **p == e.label)
        .count();
    let pct = |a: usize, b: usize| hearth_api::percent(a as f64, b as f64);
    EvalReport {
        module: model.config.module,
        split: split.into(),
        examples: examples.len(),
        accuracy: pct(right, examples.len()),
        exact_match: pct(groups.values().filter(|v| **v).count(), groups.len()),
        confusion,
    }
}
