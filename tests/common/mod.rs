//! Helpers shared by the behaviour tests: small scenes written in the test itself.

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use sim::{Env, EnvConfig, LoadOptions, Scene, SimError, load::load_scene_str};

/// A 3 x 3 m room with the agent in the middle facing +z, plus the given furniture and objects
/// (RON list items, without the surrounding brackets).
pub fn room(furniture: &str, objects: &str) -> String {
    room_with_agent(
        furniture,
        objects,
        "(position: (1.5, 1.5), rotation_deg: 0.0, horizon_deg: 30.0)",
    )
}

pub fn room_with_agent(furniture: &str, objects: &str, agent: &str) -> String {
    format!(
        r#"Scene(
    version: 1,
    room_type: Kitchen,
    rooms: [(name: "test", outline: [(0.0, 0.0), (3.0, 0.0), (3.0, 3.0), (0.0, 3.0)])],
    furniture: [{furniture}],
    objects: [{objects}],
    agent: {agent},
)"#
    )
}

/// Loads scene text under the name `test.ron`.
pub fn load(text: &str) -> Result<Scene, SimError> {
    load_scene_str(text, Path::new("test.ron"), &LoadOptions::default())
}

/// Loads scene text that must be valid.
pub fn scene(text: &str) -> Arc<Scene> {
    Arc::new(load(text).unwrap_or_else(|e| panic!("scene should load:\n{e}")))
}

/// An environment on scene text that must be valid.
pub fn env(text: &str) -> Env {
    Env::new(EnvConfig::default(), scene(text), 0).expect("env")
}

/// The diagnostics of a scene that must fail, one per line.
pub fn problems(text: &str) -> String {
    match load(text) {
        Ok(_) => panic!("scene should have been rejected"),
        Err(e) => e.to_string(),
    }
}

/// The repository's root folder.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

/// The `hearth` binary built for these tests.
pub fn hearth() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_hearth"))
}

/// Runs `hearth args`, requiring it to succeed (the failure shows both output streams); its
/// standard output and standard error.
pub fn hearth_ok(args: &[&str]) -> (String, String) {
    let out = hearth().args(args).output().unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    );
    assert!(out.status.success(), "hearth {args:?}:\n{stdout}\n{stderr}");
    (stdout, stderr)
}

/// A fresh, empty folder `hearth-<name>-<pid>` in the temporary directory.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hearth-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Every file under `dir` but the manifest, with its bytes.
pub fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if !p.ends_with("manifest.json") {
                out.insert(
                    p.strip_prefix(dir).unwrap().display().to_string(),
                    std::fs::read(&p).unwrap(),
                );
            }
        }
    }
    out
}
