//! What the CLI's end-to-end tests share: running the built binary.
#![allow(dead_code)] // each test binary uses its own part

use std::path::PathBuf;
use std::process::Command;

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `rel` under the repository root, as a string argument.
pub fn path(rel: &str) -> String {
    repo().join(rel).to_string_lossy().into_owned()
}

/// Runs `armkit args` with the self-collision table cache in a per-process temporary
/// directory; exit status, stdout, stderr.
pub fn armkit(args: &[&str]) -> (i32, String, String) {
    let cache = std::env::temp_dir().join(format!("armkit-test-cache-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_armkit"))
        .args(args)
        .env("ARMKIT_CACHE_DIR", cache)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
