//! Every scene shipped in `scenes/` loads, validates and can be walked.

mod common;

#[test]
fn every_bundled_scene_loads() {
    let dir = common::repo().join("scenes");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") && !path.ends_with("splits.ron") {
            let scene = sim::load_scene(&path, &sim::LoadOptions::default())
                .unwrap_or_else(|e| panic!("{e}"));
            assert!(!scene.entities.is_empty(), "{}", path.display());
            count += 1;
        }
    }
    assert!(count >= 2, "expected bundled scenes in {}", dir.display());
}

#[test]
fn the_main_job_visits_every_receptacle_without_a_failed_action() {
    let out = common::hearth().arg("run").output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("kitchen_1") && stdout.contains("living_room_1"),
        "{stdout}"
    );
}
