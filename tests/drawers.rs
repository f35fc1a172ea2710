//! Drawers as receptacles, in every bundled scene that has them: what is authored in a drawer
//! rests in it, opening a drawer brings its contents out where they can be seen and picked up,
//! things can be put into an open drawer, and a closed tray holds what is in it.

mod common;

use std::sync::Arc;

use sim::action::Target;
use sim::expert::find_view;
use sim::{Action, Env, EnvConfig, Scene};

/// Bundled scenes with drawers, each with a spoon authored on the floor of every drawer.
fn scenes_with_spoons_in_drawers() -> Vec<(String, Arc<Scene>, Vec<(String, String)>)> {
    let mut out = Vec::new();
    let mut files: Vec<_> = std::fs::read_dir(common::repo().join("scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron") && !p.ends_with("splits.ron"))
        .collect();
    files.sort();
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        if !text.contains("\"Drawer\"") {
            continue;
        }
        let plain = common::load(&text).unwrap();
        let mut items = String::new();
        let mut drawers = Vec::new();
        for (i, e) in plain.entities.iter().enumerate() {
            if plain.object_type(i).name != "Drawer" {
                continue;
            }
            let floor = e
                .surfaces_at(&e.pose, 0.0)
                .into_iter()
                .next()
                .unwrap_or_else(|| panic!("{}: {} has no floor", path.display(), e.id));
            items += &format!(
                "(type: \"Spoon\", position: ({}, {}, {}), rotation_deg: {}),\n",
                floor.center.x,
                floor.top() + 0.002,
                floor.center.z,
                e.pose.yaw_deg
            );
            drawers.push(e.id.to_string());
        }
        let spooned = text.replacen("objects: [", &format!("objects: [\n{items}"), 1);
        let scene = common::scene(&spooned);
        // The spoons are the scene's only ones besides those it had: match them to drawers by
        // position.
        let pairs = drawers
            .into_iter()
            .map(|d| {
                let di = scene
                    .entities
                    .iter()
                    .position(|e| e.id.as_str() == d)
                    .unwrap();
                let dp = scene.entities[di].pose.position;
                let spoon = scene
                    .entities
                    .iter()
                    .filter(|e| e.id.as_str().starts_with("Spoon_"))
                    .min_by(|a, b| {
                        let da = (a.pose.position - dp).length();
                        let db = (b.pose.position - dp).length();
                        da.total_cmp(&db)
                    })
                    .unwrap();
                (d, spoon.id.to_string())
            })
            .collect();
        out.push((path.display().to_string(), scene, pairs));
    }
    assert!(
        out.len() >= 3,
        "the bundled kitchens with drawers: {}",
        out.len()
    );
    out
}

fn object<'a>(m: &'a sim::Metadata, id: &str) -> &'a sim::env::ObjectMetadata {
    m.objects.iter().find(|o| o.id.as_str() == id).unwrap()
}

/// Goes to where `action` on `target` works and does it; panics naming the scene otherwise.
fn act(env: &mut Env, file: &str, action: Action, target: &str) -> sim::StepResult {
    let i = env.entity_index(target).unwrap();
    let view = find_view(env, i, &action, 400, 1)
        .unwrap_or_else(|| panic!("{file}: no pose from which {action} works"));
    env.place_agent(view.pose).unwrap();
    let r = env.step(&action);
    assert!(r.success, "{file}: {action}: {:?}", r.error);
    r
}

fn id(s: &str) -> Target {
    Target::ObjectId(s.to_string())
}

#[test]
fn objects_authored_in_a_drawer_rest_in_it() {
    for (file, scene, pairs) in scenes_with_spoons_in_drawers() {
        let env = Env::new(EnvConfig::default(), scene, 0).unwrap();
        let m = env.metadata();
        for (drawer, spoon) in &pairs {
            let s = object(&m, spoon);
            assert_eq!(
                s.parent_receptacles,
                vec![sim::ObjectId(drawer.clone())],
                "{file}: {spoon}"
            );
            assert!(
                object(&m, drawer)
                    .receptacle_object_ids
                    .iter()
                    .any(|o| o.as_str() == spoon),
                "{file}: {drawer} should list {spoon}"
            );
        }
    }
}

#[test]
fn opening_a_drawer_brings_its_contents_out_to_be_picked_up_and_put_back() {
    for (file, scene, pairs) in scenes_with_spoons_in_drawers() {
        let mut env = Env::new(EnvConfig::default(), scene, 0).unwrap();
        for (drawer, spoon) in &pairs {
            let before = object(&env.metadata(), spoon).position;
            let open = act(
                &mut env,
                &file,
                Action::OpenObject { target: id(drawer) },
                drawer,
            );
            let after = object(&open.metadata, spoon).position;
            assert!(
                (after - before).length() > 0.2,
                "{file}: {spoon} stayed behind when {drawer} opened ({before} → {after})"
            );
            assert_eq!(
                object(&open.metadata, spoon).parent_receptacles,
                vec![sim::ObjectId(drawer.clone())]
            );
            act(
                &mut env,
                &file,
                Action::PickupObject { target: id(spoon) },
                spoon,
            );
            let put = env.step(&Action::PutObject { target: id(drawer) });
            assert!(put.success, "{file}: PutObject {drawer}: {:?}", put.error);
            assert_eq!(
                object(&put.metadata, spoon).parent_receptacles,
                vec![sim::ObjectId(drawer.clone())]
            );
            let close = env.step(&Action::CloseObject { target: id(drawer) });
            assert!(
                close.success,
                "{file}: CloseObject {drawer}: {:?}",
                close.error
            );
            let closed = object(&close.metadata, spoon);
            assert_eq!(
                closed.parent_receptacles,
                vec![sim::ObjectId(drawer.clone())]
            );
            assert!(
                !closed.visible.unwrap(),
                "{file}: {spoon} seen in a closed drawer"
            );
        }
    }
}

#[test]
fn regression_objects_fell_through_closed_drawer_trays() {
    for (file, scene, pairs) in scenes_with_spoons_in_drawers() {
        let mut env = Env::new(EnvConfig::default(), scene, 0).unwrap();
        let start = env.metadata();
        // Any action that sets the physics stepping (here, taking an object from elsewhere and
        // turning with it) let the contents of closed drawers sink through their trays.
        let other = start
            .objects
            .iter()
            .find(|o| o.object_type == "Apple" && !o.parent_receptacles.is_empty())
            .map(|o| o.id.to_string())
            .unwrap_or_else(|| panic!("{file}: an apple to take"));
        act(
            &mut env,
            &file,
            Action::PickupObject { target: id(&other) },
            &other,
        );
        for _ in 0..4 {
            assert!(env.step(&Action::RotateLeft).success);
        }
        let end = env.metadata();
        for (drawer, spoon) in &pairs {
            let (a, b) = (object(&start, spoon), object(&end, spoon));
            assert!(
                (a.position - b.position).length() < 0.002,
                "{file}: {spoon} in {drawer} moved from {} to {}",
                a.position,
                b.position
            );
            assert_eq!(b.parent_receptacles, vec![sim::ObjectId(drawer.clone())]);
        }
    }
}
