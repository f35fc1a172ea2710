//! Training examples for the two language modules, from ALFRED trajectories.

use hearth_api::SubgoalKind;

use crate::alfred_data::{Trajectory, object_class};

/// The PCC's classes: ALFRED's eight subgoal types (NoOp excluded), in the interface crate's
/// one order (`SubgoalKind::ALL`, MCR-Agent's `action_high` order).
pub fn subgoal_classes() -> Vec<String> {
    SubgoalKind::ALL
        .iter()
        .map(|k| k.name().to_string())
        .collect()
}

/// Which module.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Module {
    /// Policy composition controller: instruction → subgoal type.
    Pcc,
    /// Object encoding module: subtask language → the first object interacted with.
    Oem,
}

impl std::str::FromStr for Module {
    type Err = String;
    fn from_str(s: &str) -> Result<Module, String> {
        match s {
            "pcc" => Ok(Module::Pcc),
            "oem" => Ok(Module::Oem),
            _ => Err(format!("unknown module {s:?} (pcc or oem)")),
        }
    }
}

/// One text and its label; `group` ties the examples of one annotation together.
#[derive(Clone, Debug, PartialEq)]
pub struct Example {
    pub text: String,
    pub label: String,
    pub group: usize,
}

/// Each step-by-step instruction with its subgoal type (`high_pddl` aligned with `high_descs`,
/// NoOp excluded). Annotations whose instruction count does not match the subgoals are skipped.
pub fn pcc_examples(trajs: &[Trajectory]) -> Vec<Example> {
    let mut out = Vec::new();
    let mut group = 0;
    for t in trajs {
        let subgoals: Vec<&str> = t
            .high
            .iter()
            .map(|h| h.action.as_str())
            .filter(|a| *a != "NoOp")
            .collect();
        for ann in &t.anns {
            if ann.high_descs.len() != subgoals.len() {
                continue;
            }
            for (text, label) in ann.high_descs.iter().zip(&subgoals) {
                out.push(Example {
                    text: text.clone(),
                    label: label.to_string(),
                    group,
                });
            }
            group += 1;
        }
    }
    out
}

/// For each navigation subgoal followed by interactions: the navigation instruction joined with
/// the interaction instructions up to the next navigation → the class of the first object the
/// expert interacts with after it (AI2-THOR types, sliced types and parts such as SinkBasin).
pub fn oem_examples(trajs: &[Trajectory]) -> Vec<Example> {
    let mut out = Vec::new();
    let mut group = 0;
    for t in trajs {
        let subgoals: Vec<(usize, &str)> = t
            .high
            .iter()
            .enumerate()
            .map(|(i, h)| (i, h.action.as_str()))
            .filter(|(_, a)| *a != "NoOp")
            .collect();
        for ann in &t.anns {
            if ann.high_descs.len() != subgoals.len() {
                continue;
            }
            for (k, &(high_idx, action)) in subgoals.iter().enumerate() {
                if action != "GotoLocation" {
                    continue;
                }
                let mut text = ann.high_descs[k].clone();
                let mut end = k + 1;
                while end < subgoals.len() && subgoals[end].1 != "GotoLocation" {
                    text.push(' ');
                    text.push_str(&ann.high_descs[end]);
                    end += 1;
                }
                if end == k + 1 {
                    continue;
                }
                let first = t.low.iter().find(|a| {
                    a.high_idx > high_idx
                        && a.high_idx <= subgoals[end - 1].0
                        && a.object_id.is_some()
                });
                if let Some(id) = first.and_then(|a| a.object_id.as_deref()) {
                    out.push(Example {
                        text,
                        label: object_class(id),
                        group,
                    });
                }
            }
            group += 1;
        }
    }
    out
}
