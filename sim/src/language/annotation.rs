//! Writing the goal and step-by-step instructions of a demonstration.

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use super::names::{colour_name, noun, nouns, plural};
use super::phrases::*;
use crate::action::Action;
use crate::expert::{Demonstration, Subgoal, SubgoalKind};
use crate::rng::Rng;
use crate::task::TaskType;
use crate::types::wrap_deg;
pub use hearth_api::Annotation;

/// `count` annotations of `demo`, each drawn with its own random stream from `seed`.
pub fn annotate(demo: &Demonstration, seed: u64, count: usize) -> Vec<Annotation> {
    (0..count)
        .map(|k| {
            let mut rng = Rng::new(seed ^ (0x9E37_79B9_7F4A_7C15u64.wrapping_mul(k as u64 + 1)));
            let words = Words { rng: &mut rng };
            write(demo, words, k)
        })
        .collect()
}

struct Words<'a> {
    rng: &'a mut Rng,
}

impl Words<'_> {
    fn pick<'s>(&mut self, list: &[&'s str]) -> &'s str {
        list[self.rng.below(list.len())]
    }

    fn chance(&mut self, percent: usize) -> bool {
        self.rng.below(100) < percent
    }

    /// A name of `type_name`.
    fn noun(&mut self, type_name: &str) -> String {
        let n = nouns(type_name).len();
        // The first name is the common one: give it half the draws.
        let k = if self.chance(50) {
            0
        } else {
            self.rng.below(n)
        };
        noun(type_name, k)
    }
}

fn fill(template: &str, pairs: &[(&str, &str)]) -> String {
    let mut s = template.to_string();
    for (k, v) in pairs {
        s = s.replace(&format!("{{{k}}}"), v);
    }
    s
}

fn sentence(s: &str) -> String {
    let s = articles(s);
    let mut c = s.chars();
    let mut out: String = match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    };
    if !out.ends_with('.') {
        out.push('.');
    }
    out
}

/// "a" → "an" before a vowel.
fn articles(s: &str) -> String {
    let words: Vec<&str> = s.split(' ').collect();
    let mut out = Vec::with_capacity(words.len());
    for (i, w) in words.iter().enumerate() {
        let next_vowel = words
            .get(i + 1)
            .and_then(|n| n.chars().next())
            .is_some_and(|c| "aeiouAEIOU".contains(c));
        out.push(match *w {
            "a" if next_vowel => "an",
            "A" if next_vowel => "An",
            "a" if words.get(i + 1) == Some(&"keys") => "some",
            other => other,
        });
    }
    out.join(" ")
}

/// "in" for containers, "on" for surfaces.
fn prep(receptacle: &str) -> &'static str {
    const INSIDE: [&str; 16] = [
        "Fridge",
        "Drawer",
        "Cabinet",
        "Microwave",
        "Box",
        "GarbageCan",
        "SinkBasin",
        "BathtubBasin",
        "Mug",
        "Cup",
        "Bowl",
        "Pot",
        "LaundryHamper",
        "Safe",
        "Pan",
        "Toilet",
    ];
    if INSIDE.contains(&receptacle) {
        "in"
    } else {
        "on"
    }
}

fn write(demo: &Demonstration, mut w: Words<'_>, k: usize) -> Annotation {
    let task = &demo.task;
    let object = task.goal_object();
    let o = w.noun(&object);
    let os = plural(&w.noun(&object));
    let r = if task.parent_target.is_empty() {
        String::new()
    } else {
        w.noun(&task.parent_target)
    };
    let p = prep(&task.parent_target);
    let m = if task.mrecep_target.is_empty() {
        String::new()
    } else {
        w.noun(&task.mrecep_target)
    };
    let l = if task.toggle_target.is_empty() {
        String::new()
    } else {
        w.noun(&task.toggle_target)
    };
    let goal = match task.task_type {
        TaskType::PickAndPlaceSimple => GOAL_SIMPLE,
        TaskType::PickTwoObjAndPlace => GOAL_TWO,
        TaskType::LookAtObjInLight => GOAL_LOOK,
        TaskType::PickCleanThenPlaceInRecep => GOAL_CLEAN,
        TaskType::PickHeatThenPlaceInRecep => GOAL_HEAT,
        TaskType::PickCoolThenPlaceInRecep => GOAL_COOL,
        TaskType::PickAndPlaceWithMovableRecep => GOAL_MRECEP,
    };
    let mut task_desc = fill(
        w.pick(goal),
        &[
            ("o", &o),
            ("os", &os),
            ("r", &r),
            ("p", p),
            ("m", &m),
            ("l", &l),
        ],
    );
    if task.object_sliced && w.chance(50) {
        let whole = w.noun(&task.object_target);
        let prefix = fill(w.pick(GOAL_SLICED_PREFIX), &[("w", &whole)]);
        let mut rest = task_desc.chars();
        let lowered: String = rest
            .next()
            .map(|c| c.to_lowercase().chain(rest).collect())
            .unwrap_or_default();
        task_desc = format!("{prefix}{lowered}");
    }
    let high_descs = (0..demo.subgoals.len())
        .map(|i| sentence(&describe(demo, i, &mut w)))
        .collect();
    Annotation {
        assignment_id: format!("hearth_{k}"),
        task_desc: sentence(&task_desc),
        high_descs,
    }
}

/// A referring expression for a subgoal's target: its name, sometimes with its colour, where it
/// lies or which side of the agent it is on (always something when the type is not unique).
fn refer(s: &Subgoal, w: &mut Words<'_>) -> String {
    let c = &s.context;
    let name = w.noun(&c.target_type);
    let ambiguous = c.same_type > 1;
    let roll = w.rng.below(if ambiguous { 3 } else { 6 });
    match roll {
        0 => format!("{} {name}", colour_name(c.target_colour)),
        1 => {
            let to =
                c.target_position - glam::Vec3::new(c.agent.position.x, 0.0, c.agent.position.y);
            let bearing = wrap_deg(to.x.atan2(to.z).to_degrees() - c.agent.rotation_deg);
            let bearing = if bearing > 180.0 {
                bearing - 360.0
            } else {
                bearing
            };
            let side = if bearing.abs() < 30.0 {
                "in front of you"
            } else if bearing.abs() > 135.0 {
                "behind you"
            } else if bearing > 0.0 {
                "on your right"
            } else {
                "on your left"
            };
            format!("{name} {side}")
        }
        2 => match &c.on {
            Some(on) => format!("{name} {} the {}", prep(on), w.noun(on)),
            None => name,
        },
        _ => name,
    }
}

fn describe(demo: &Demonstration, i: usize, w: &mut Words<'_>) -> String {
    let s = &demo.subgoals[i];
    match s.kind {
        SubgoalKind::GotoLocation => navigation(demo, i, w),
        SubgoalKind::PickupObject => {
            let o = refer(s, w);
            match (&s.context.on, w.chance(35)) {
                (Some(on), true) => fill(
                    w.pick(PICKUP_FROM),
                    &[("o", &w.noun(&s.context.target_type)), ("on", &w.noun(on))],
                ),
                _ => fill(w.pick(PICKUP), &[("o", &o)]),
            }
        }
        SubgoalKind::PutObject => {
            let held = s.args.first().cloned().unwrap_or_default();
            let recep = s.args.get(1).cloned().unwrap_or_default();
            fill(
                w.pick(PUT),
                &[
                    ("o", &w.noun(&held)),
                    ("r", &w.noun(&recep)),
                    ("p", prep(&recep)),
                ],
            )
        }
        SubgoalKind::CleanObject => fill(w.pick(CLEAN), &[("o", &w.noun(&s.args[0]))]),
        SubgoalKind::HeatObject => fill(w.pick(HEAT), &[("o", &w.noun(&s.args[0]))]),
        SubgoalKind::CoolObject => fill(w.pick(COOL), &[("o", &w.noun(&s.args[0]))]),
        SubgoalKind::SliceObject => fill(w.pick(SLICE), &[("o", &refer(s, w))]),
        SubgoalKind::ToggleObject => fill(w.pick(TOGGLE), &[("l", &w.noun(&s.args[0]))]),
    }
}

/// Describes the walk of GotoLocation subgoal `i` from its actions: the turns, how far, where
/// to, and a landmark near the destination.
fn navigation(demo: &Demonstration, i: usize, w: &mut Words<'_>) -> String {
    let s = &demo.subgoals[i];
    let location = s
        .args
        .first()
        .cloned()
        .unwrap_or_else(|| s.context.target_type.clone());
    let mut dest = w.noun(&location);
    if let Some(x) = s
        .context
        .landmark
        .as_ref()
        .filter(|x| **x != location && !location.starts_with(x.as_str()))
        && w.chance(40)
    {
        dest = format!("{dest} {}", fill(w.pick(NEAR), &[("x", &w.noun(x))]));
    }
    if w.chance(25) {
        return fill(w.pick(SHORT_GOTO), &[("dest", &dest)]);
    }
    // Runs of (turn, steps ahead).
    let mut legs: Vec<(i32, usize)> = Vec::new();
    let mut looks = 0i32;
    let mut turn = 0i32;
    for a in demo.actions_of(i) {
        match a.action {
            Action::RotateLeft => turn -= 1,
            Action::RotateRight => turn += 1,
            Action::MoveAhead => match legs.last_mut() {
                Some(last) if turn == 0 => last.1 += 1,
                _ => {
                    legs.push((turn, 1));
                    turn = 0;
                }
            },
            Action::LookDown => looks += 1,
            Action::LookUp => looks -= 1,
            _ => {}
        }
    }
    if turn != 0 {
        legs.push((turn, 0));
    }
    let mut parts: Vec<String> = Vec::new();
    let shown = legs.len().min(3);
    for (n, &(t, ahead)) in legs.iter().take(shown).enumerate() {
        let t = t.rem_euclid(4);
        let turn = match t {
            1 => Some(w.pick(TURN_RIGHT)),
            2 => Some(w.pick(TURN_AROUND)),
            3 => Some(w.pick(TURN_LEFT)),
            _ => None,
        };
        let last = n + 1 == shown;
        let mut leg = String::new();
        if let Some(t) = turn {
            leg.push_str(t);
        }
        if ahead > 0 {
            let go = if ahead <= 2 {
                w.pick(AHEAD_SHORT).to_string()
            } else {
                // Numbers in words, and steps rather than metres: ALFRED's vocabulary has
                // neither digits nor "meters".
                let d = match w.rng.below(3) {
                    0 => format!("about {} steps", number_word(ahead)),
                    1 => format!("{} steps", number_word(ahead)),
                    _ => "a few steps".to_string(),
                };
                fill(w.pick(AHEAD), &[("d", &d)])
            };
            if !leg.is_empty() {
                leg.push_str(" and ");
            }
            leg.push_str(&go);
        }
        if last {
            if legs.len() > shown {
                leg.push_str(", then keep going");
            }
            let to = fill(w.pick(TO_DEST), &[("dest", &dest)]);
            if leg.is_empty() {
                leg = format!("go {to}")
            } else {
                leg = format!("{leg} {to}")
            }
        }
        if !leg.is_empty() {
            parts.push(leg);
        }
    }
    if parts.is_empty() {
        parts.push(format!("go {}", fill(w.pick(TO_DEST), &[("dest", &dest)])));
    }
    let mut text = parts.join(", then ");
    if looks >= 2 {
        text = format!("{text} and {}", w.pick(LOOK_DOWN));
    } else if looks <= -2 {
        text = format!("{text} and {}", w.pick(LOOK_UP));
    }
    text
}

/// Vocabulary and variety of a set of annotations.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LanguageStats {
    /// Annotations counted.
    pub annotations: usize,
    /// Step-by-step instructions counted.
    pub instructions: usize,
    /// Distinct lower-cased words over goals and instructions.
    pub vocabulary: usize,
    /// Share of step-by-step instructions that are distinct, percent.
    pub distinct_instructions_pct: f64,
    /// Share of goal statements that are distinct, percent.
    pub distinct_goals_pct: f64,
}

impl LanguageStats {
    /// Counts over `anns`.
    pub fn of<'a>(anns: impl IntoIterator<Item = &'a Annotation>) -> LanguageStats {
        let mut words = BTreeSet::new();
        let mut steps = BTreeSet::new();
        let mut goals = BTreeSet::new();
        let (mut n, mut instructions) = (0, 0);
        for a in anns {
            n += 1;
            goals.insert(a.task_desc.clone());
            for t in std::iter::once(&a.task_desc).chain(&a.high_descs) {
                for word in t
                    .split(|c: char| !c.is_alphanumeric())
                    .filter(|w| !w.is_empty())
                {
                    words.insert(word.to_lowercase());
                }
            }
            for h in &a.high_descs {
                instructions += 1;
                steps.insert(h.clone());
            }
        }
        let pct = |a: usize, b: usize| hearth_api::percent(a as f64, b as f64);
        LanguageStats {
            annotations: n,
            instructions,
            vocabulary: words.len(),
            distinct_instructions_pct: pct(steps.len(), instructions),
            distinct_goals_pct: pct(goals.len(), n),
        }
    }
}

/// A count of steps in words, as ALFRED's annotators write them ("eight"); past ten, "many"
/// (ALFRED's instructions have no "eleven" to "twenty").
fn number_word(n: usize) -> &'static str {
    const WORDS: [&str; 11] = [
        "no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
    ];
    WORDS.get(n).copied().unwrap_or("many")
}
