//! Every scene shipped in `scenes/` loads, validates and can be walked.

mod common;

#[test]
fn every_bundled_scene_loads_five_per_room_type_each_with_thirty_objects_or_more() {
    let dir = common::repo().join("scenes");
    let mut per_room = std::collections::BTreeMap::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") && !path.ends_with("splits.ron") {
            let scene = sim::load_scene(&path, &sim::LoadOptions::default())
                .unwrap_or_else(|e| panic!("{e}"));
            assert!(
                scene.entities.len() >= 30,
                "{}: {} objects",
                path.display(),
                scene.entities.len()
            );
            *per_room
                .entry(format!("{:?}", scene.room_type))
                .or_insert(0) += 1;
        }
    }
    let want: std::collections::BTreeMap<String, i32> =
        ["Bathroom", "Bedroom", "Kitchen", "LivingRoom"]
            .into_iter()
            .map(|r| (r.to_string(), 5))
            .collect();
    assert_eq!(
        per_room,
        want,
        "the twenty bundled scenes in {}",
        dir.display()
    );
}

#[test]
fn the_main_job_generates_an_unseen_split_scores_the_expert_and_writes_a_gif() {
    let dir = std::env::temp_dir().join(format!("hearth-main-job-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = common::hearth()
        .args(["run", "--episodes", "14", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for row in [
        "pick_and_place_simple",
        "look_at_obj_in_light",
        "GotoLocation",
        "all ",
    ] {
        assert!(stdout.contains(row), "table lacks {row}:\n{stdout}");
    }
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    assert_eq!(
        (results["sr"].as_f64(), results["episodes"].as_u64()),
        (Some(100.0), Some(14))
    );
    let gif = std::fs::read(dir.join("episode.gif")).unwrap();
    assert!(
        gif.starts_with(b"GIF89a") && gif.len() > 10_000,
        "{} bytes",
        gif.len()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
