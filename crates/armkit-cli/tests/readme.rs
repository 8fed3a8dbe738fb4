//! The README is a test: every command of its ```` ```sh ```` blocks runs, in order and as
//! printed, against the built binary in a scratch directory that holds the repository's
//! `tests/`, `examples/` and `tools/` (files a command needs are there or made by an earlier
//! command). Each must exit with the status the README states (a trailing `# exit N`; 0 when
//! none), and an `armkit` command's stdout must be JSON (one or more documents; `armkit demo`
//! without `--json` prints a table, a usage error prints nothing).
//!
//! Skipped, and listed on stderr when the test runs: blocks marked ```` ```sh skip (reason) ````
//! and the `cargo` commands (building and testing the workspace, which is what runs this test).

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// One command of the README: the shell text (continuation lines joined), the block's skip
/// reason if any, and the line it starts on.
struct Example {
    line: usize,
    command: String,
    skip: Option<String>,
}

/// Where a line of the README is.
enum Block {
    /// Outside code blocks.
    Prose,
    /// In a block of another language (not run).
    Other,
    /// In an `sh` block; `Some(reason)` when it is marked `sh skip (reason)`.
    Shell(Option<String>),
}

/// The commands of every `sh` block of `markdown`.
fn examples(markdown: &str) -> Vec<Example> {
    let mut out = Vec::new();
    let mut block = Block::Prose;
    let mut pending: Option<(usize, String)> = None;
    for (i, line) in markdown.lines().enumerate() {
        let trimmed = line.trim();
        if let Some(info) = trimmed.strip_prefix("```") {
            block = match block {
                Block::Prose if info == "sh" => Block::Shell(None),
                Block::Prose if info.starts_with("sh skip") => Block::Shell(Some(
                    info["sh skip".len()..]
                        .trim()
                        .trim_matches(['(', ')'])
                        .to_owned(),
                )),
                Block::Prose if info.starts_with("sh") => {
                    panic!("README line {}: unknown block {info:?}", i + 1)
                }
                Block::Prose => Block::Other,
                _ => Block::Prose,
            };
            continue;
        }
        let Block::Shell(skip) = &block else { continue };
        let (start, mut text) = pending.take().unwrap_or((i + 1, String::new()));
        if text.is_empty() && (trimmed.is_empty() || trimmed.starts_with('#')) {
            continue;
        }
        match trimmed.strip_suffix('\\') {
            Some(head) => {
                text.push_str(head.trim_end());
                text.push(' ');
                pending = Some((start, text));
            }
            None => {
                text.push_str(trimmed);
                out.push(Example {
                    line: start,
                    command: text,
                    skip: skip.clone(),
                });
            }
        }
    }
    out
}

/// The exit status a command's trailing comment states (`# exit N`), else 0.
fn expected_status(command: &str) -> i32 {
    command
        .split_once('#')
        .and_then(|(_, comment)| comment.trim().strip_prefix("exit "))
        .and_then(|rest| rest.split(|c: char| !c.is_ascii_digit()).next())
        .and_then(|n| n.parse().ok())
        .unwrap_or(0)
}

/// Whether `text` is one or more JSON documents.
fn is_json_stream(text: &str) -> bool {
    let mut stream = serde_json::Deserializer::from_str(text).into_iter::<serde_json::Value>();
    let mut any = false;
    for item in &mut stream {
        if item.is_err() {
            return false;
        }
        any = true;
    }
    any
}

fn link(scratch: &Path, name: &str) {
    #[cfg(unix)]
    std::os::unix::fs::symlink(repo().join(name), scratch.join(name)).unwrap();
    #[cfg(not(unix))]
    panic!("the README test needs symbolic links ({name})");
}

#[test]
fn every_readme_command_runs_as_printed() {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let all = examples(&readme);
    assert!(all.len() > 30, "only {} README commands found", all.len());
    let scratch = std::env::temp_dir().join(format!("armkit-readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).unwrap();
    for name in ["tests", "examples", "tools"] {
        link(&scratch, name);
    }
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_armkit"));
    let path = format!(
        "{}:{}",
        bin.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut failures = Vec::new();
    let mut ran = 0;
    for ex in &all {
        let skip = ex.skip.clone().or_else(|| {
            ex.command
                .starts_with("cargo ")
                .then(|| "builds or tests the workspace".to_owned())
        });
        if let Some(reason) = skip {
            eprintln!("README:{} skipped ({reason}): {}", ex.line, ex.command);
            continue;
        }
        let status = expected_status(&ex.command);
        let out = Command::new("sh")
            .arg("-c")
            .arg(&ex.command)
            .current_dir(&scratch)
            .env("PATH", &path)
            .env("ARMKIT_CACHE_DIR", scratch.join("cache"))
            .output()
            .unwrap();
        ran += 1;
        let code = out.status.code().unwrap_or(-1);
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        let mut problems = Vec::new();
        if code != status {
            problems.push(format!("exit {code}, README says {status}"));
        }
        let shell_command = ex.command.split('#').next().unwrap_or("");
        let is_armkit = shell_command.trim_start().starts_with("armkit ");
        let table = shell_command.contains("armkit demo") && !shell_command.contains("--json");
        if is_armkit && status != 2 && !table && !is_json_stream(&stdout) {
            problems.push("stdout is not JSON".to_owned());
        }
        if status == 2 && !stdout.trim().is_empty() {
            problems.push("a usage error printed on stdout".to_owned());
        }
        if !problems.is_empty() {
            let head: String = stdout.chars().take(300).collect();
            failures.push(format!(
                "README:{}: {}\n  {}\n  stdout: {head}\n  stderr: {}",
                ex.line,
                ex.command,
                problems.join("; "),
                stderr.trim()
            ));
        }
    }
    eprintln!("README: {ran} commands run");
    std::fs::remove_dir_all(&scratch).ok();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn examples_are_read_as_the_shell_would() {
    let md = "text\n```sh\narmkit a \\\n  --b 1   # c\n\n# comment\necho x > f # exit 1\n```\n\
              ```sh skip (needs X)\nrun-me\n```\n```json\n{\"not\": \"run\"}\n```\n";
    let ex = examples(md);
    assert_eq!(ex.len(), 3);
    assert_eq!(ex[0].command, "armkit a --b 1   # c");
    assert_eq!((ex[0].line, ex[1].line), (3, 7));
    assert_eq!(expected_status(&ex[0].command), 0);
    assert_eq!(expected_status(&ex[1].command), 1);
    assert_eq!(ex[2].skip.as_deref(), Some("needs X"));
    assert!(is_json_stream("{\"a\": 1}\n{\"b\": 2}"));
    assert!(!is_json_stream("table\n"));
    assert!(!is_json_stream(""));
}
