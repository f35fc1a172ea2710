//! How closely a set of tasks follows ALFRED's: the shares of object types and of parent
//! receptacle types, the total-variation distance between them and ALFRED's training tasks, and
//! the types one side has and the other never uses.

use std::collections::{BTreeMap, BTreeSet};

use serde::Serialize;

use super::TaskParams;
use super::alfred_tasks::AlfredTasks;

/// One type's share of the tasks on each side, percent.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TypeShare {
    pub name: String,
    pub alfred_pct: f64,
    pub hearth_pct: f64,
}

/// The comparison of one kind of type (objects, or parent receptacles).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TypeCoverage {
    /// Total-variation distance between the two distributions: half the sum of the absolute
    /// differences of the shares (0 identical, 1 disjoint).
    pub tv_distance: f64,
    /// Types ALFRED's tasks use that these tasks never do.
    pub missing: Vec<String>,
    /// Types these tasks use that ALFRED's never do.
    pub extra: Vec<String>,
    /// Every type of either side, by ALFRED's share (largest first), then name.
    pub shares: Vec<TypeShare>,
}

/// A dataset split's tasks against ALFRED's training tasks.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Coverage {
    pub split: String,
    pub tasks: usize,
    /// `object_target` of every task.
    pub objects: TypeCoverage,
    /// `parent_target` of the tasks that have one (all but the look-at task).
    pub parents: TypeCoverage,
}

fn counts<'a>(names: impl Iterator<Item = &'a str>) -> BTreeMap<String, f64> {
    let mut m = BTreeMap::new();
    for n in names.filter(|n| !n.is_empty()) {
        *m.entry(n.to_string()).or_insert(0.0) += 1.0;
    }
    m
}

fn compare(alfred: &BTreeMap<String, f64>, hearth: &BTreeMap<String, f64>) -> TypeCoverage {
    let total = |m: &BTreeMap<String, f64>| m.values().sum::<f64>().max(1.0);
    let (ta, th) = (total(alfred), total(hearth));
    let names: BTreeSet<&String> = alfred.keys().chain(hearth.keys()).collect();
    let mut shares: Vec<TypeShare> = names
        .into_iter()
        .map(|n| TypeShare {
            name: n.clone(),
            alfred_pct: 100.0 * alfred.get(n).copied().unwrap_or(0.0) / ta,
            hearth_pct: 100.0 * hearth.get(n).copied().unwrap_or(0.0) / th,
        })
        .collect();
    let tv = shares
        .iter()
        .map(|s| (s.alfred_pct - s.hearth_pct).abs())
        .sum::<f64>()
        / 200.0;
    shares.sort_by(|a, b| {
        b.alfred_pct
            .total_cmp(&a.alfred_pct)
            .then(a.name.cmp(&b.name))
    });
    TypeCoverage {
        tv_distance: tv,
        missing: alfred
            .keys()
            .filter(|n| !hearth.contains_key(*n))
            .cloned()
            .collect(),
        extra: hearth
            .keys()
            .filter(|n| !alfred.contains_key(*n))
            .cloned()
            .collect(),
        shares,
    }
}

/// Compares `tasks` (one split's) with ALFRED's training tasks.
pub fn coverage(split: &str, tasks: &[TaskParams], alfred: &AlfredTasks) -> Coverage {
    let weighted = |f: fn(&TaskParams) -> &str| {
        let mut m = BTreeMap::new();
        for (_, p, n) in alfred.iter() {
            let name = f(p);
            if !name.is_empty() {
                *m.entry(name.to_string()).or_insert(0.0) += n as f64;
            }
        }
        m
    };
    fn objects(p: &TaskParams) -> &str {
        &p.object_target
    }
    fn parents(p: &TaskParams) -> &str {
        &p.parent_target
    }
    Coverage {
        split: split.to_string(),
        tasks: tasks.len(),
        objects: compare(&weighted(objects), &counts(tasks.iter().map(objects))),
        parents: compare(&weighted(parents), &counts(tasks.iter().map(parents))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::TaskType;

    fn task(object: &str, parent: &str) -> TaskParams {
        TaskParams {
            task_type: TaskType::PickAndPlaceSimple,
            object_target: object.into(),
            parent_target: parent.into(),
            mrecep_target: String::new(),
            toggle_target: String::new(),
            object_sliced: false,
        }
    }

    #[test]
    fn alfreds_own_tasks_are_at_distance_zero_and_disjoint_ones_at_one() {
        let alfred = AlfredTasks::bundled();
        let own: Vec<TaskParams> = alfred
            .iter()
            .flat_map(|(_, p, n)| std::iter::repeat_n(p.clone(), n as usize))
            .collect();
        let c = coverage("train", &own, alfred);
        assert!(c.objects.tv_distance < 1e-9 && c.parents.tv_distance < 1e-9);
        assert!(c.objects.missing.is_empty() && c.parents.extra.is_empty());
        let odd = coverage("x", &[task("Unicorn", "Cloud")], alfred);
        assert!((odd.objects.tv_distance - 1.0).abs() < 1e-9);
        assert_eq!(odd.parents.extra, ["Cloud"]);
        assert!(odd.parents.missing.contains(&"Drawer".to_string()));
    }
}
