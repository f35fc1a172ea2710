//! Where a Hearth binary finds its bundled `assets/` (URDF models, the shipped language models)
//! and `scenes/`: an environment variable, next to the executable, an installed prefix, then
//! the source tree it was built from. A copied or installed binary works without the tree.

use std::path::{Path, PathBuf};

/// Environment variable naming the assets folder.
pub const ASSETS_ENV: &str = "HEARTH_ASSETS";
/// Environment variable naming the bundled scenes folder.
pub const SCENES_ENV: &str = "HEARTH_SCENES";

/// The folders searched for `name` (`assets` or `scenes`), in order: `$<env>`; `<exe dir>/<name>`;
/// `<exe dir>/../share/hearth/<name>` (an installed prefix); the source tree Hearth was built
/// from.
pub fn search_path(name: &str, env: &str) -> Vec<PathBuf> {
    let mut dirs = Vec::new();
    if let Some(d) = std::env::var_os(env) {
        dirs.push(PathBuf::from(d));
    }
    if let Some(exe_dir) = std::env::current_exe()
        .ok()
        .and_then(|e| e.canonicalize().ok())
        .and_then(|e| e.parent().map(Path::to_path_buf))
    {
        dirs.push(exe_dir.join(name));
        dirs.push(exe_dir.join("../share/hearth").join(name));
    }
    dirs.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(name));
    dirs
}

/// The first folder of [`search_path`] that exists; where the variable is set, that folder
/// whether it exists or not (so that a wrong setting is reported, not silently bypassed).
fn locate(name: &str, env: &str, marker: &str) -> PathBuf {
    let dirs = search_path(name, env);
    if std::env::var_os(env).is_some() {
        return dirs[0].clone();
    }
    dirs.iter()
        .find(|d| d.join(marker).exists())
        .cloned()
        .unwrap_or_else(|| dirs.last().cloned().unwrap_or_default())
}

/// The assets folder: `$HEARTH_ASSETS`, else the first of [`search_path`] that holds `urdf/`.
pub fn default_assets_dir() -> PathBuf {
    locate("assets", ASSETS_ENV, "urdf")
}

/// The bundled scenes folder: `$HEARTH_SCENES`, else the first of [`search_path`] that holds
/// `splits.ron`.
pub fn bundled_scenes_dir() -> PathBuf {
    locate("scenes", SCENES_ENV, "splits.ron")
}

/// A sentence for messages about a missing bundled file: where Hearth looked and how to point it
/// elsewhere.
pub fn where_looked(name: &str, env: &str) -> String {
    let dirs: Vec<String> = search_path(name, env)
        .iter()
        .map(|d| d.display().to_string())
        .collect();
    format!(
        "Hearth looks for its {name} folder in ${env}, then in {}; copy `{name}/` next to the \
         binary or set {env}",
        dirs.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_source_tree_is_the_last_resort() {
        let dirs = search_path("assets", "HEARTH_TEST_UNSET_VARIABLE");
        assert!(dirs.last().unwrap().ends_with("sim/../assets"));
        assert!(dirs.len() >= 3, "{dirs:?}");
        assert!(default_assets_dir().join("urdf").is_dir());
        assert!(bundled_scenes_dir().join("splits.ron").is_file());
    }
}
