//! Perception on rendered frames: the oracle's instances are the objects in view with their
//! classes, and MOCA's selection follows the same object as the agent moves.

mod common;

use agent::perception::{InstanceSelector, MaskClass, oracle_instances};
use sim::Action;

/// Two mugs and a cup on a table in front of the agent.
fn two_mugs() -> sim::Env {
    common::env(&common::room(
        r#"(type: "DiningTable", position: (1.5, 0.0, 2.4))"#,
        r#"(type: "Mug", position: (1.25, 0.76, 2.3)),
           (type: "Mug", position: (1.75, 0.76, 2.3)),
           (type: "Cup", position: (1.5, 0.76, 2.5))"#,
    ))
}

#[test]
fn the_oracle_reports_each_object_in_view_with_its_class_and_exact_pixels() {
    let mut env = two_mugs();
    let metadata = env.metadata();
    let frame = env.frame().unwrap().clone();
    let instances = oracle_instances(&frame, &metadata);
    let mug = MaskClass::from_name("Mug").unwrap();
    let mugs: Vec<_> = instances.iter().filter(|i| i.class == mug).collect();
    assert_eq!(mugs.len(), 2, "{instances:?}");
    let cup = MaskClass::from_name("Cup").unwrap();
    assert_eq!(instances.iter().filter(|i| i.class == cup).count(), 1);
    for (k, id) in ["Mug_1", "Mug_2"].into_iter().enumerate() {
        let i = env.entity_index(id).unwrap();
        assert_eq!(mugs[k].mask, frame.entity_mask(i), "{id}'s pixels");
    }
}

#[test]
fn selection_takes_the_best_score_then_follows_the_same_mug_as_the_agent_moves() {
    let mut env = two_mugs();
    let mug = MaskClass::from_name("Mug").unwrap();
    let mug_2 = env.entity_index("Mug_2").unwrap();
    let scored = |env: &mut sim::Env, scores: [f32; 2]| {
        let metadata = env.metadata();
        let frame = env.frame().unwrap().clone();
        let mut instances = oracle_instances(&frame, &metadata);
        let mut k = 0;
        for i in instances.iter_mut().filter(|i| i.class == mug) {
            i.score = scores[k];
            k += 1;
        }
        (instances, frame)
    };
    let mut selector = InstanceSelector::new();
    // Mug_2 scores best at first.
    let (instances, frame) = scored(&mut env, [0.8, 0.9]);
    assert_eq!(
        selector.select(&instances, mug).unwrap().mask,
        frame.entity_mask(mug_2)
    );
    // A step to the left: both mugs moved in the picture and Mug_1 now scores best, but the
    // selector keeps to the mug nearest the one it chose.
    assert!(env.step(&Action::MoveLeft).success);
    let (instances, frame) = scored(&mut env, [0.95, 0.5]);
    assert_eq!(
        selector.select(&instances, mug).unwrap().mask,
        frame.entity_mask(mug_2)
    );
    selector.new_subgoal();
    let mug_1 = env.entity_index("Mug_1").unwrap();
    assert_eq!(
        selector.select(&instances, mug).unwrap().mask,
        frame.entity_mask(mug_1)
    );
}
