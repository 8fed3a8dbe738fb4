//! The stable smoke run of the fuzz targets: each target replays its committed corpus
//! (`corpus/NAME/`), then runs random mutations of it (bit flips, byte edits, insertions and
//! deletions, tokens of the text formats, splices of two entries) until its time budget is
//! spent. Inputs that panic or take longer than the hang limit are written to
//! `artifacts/NAME/` and fail the run (exit status 1).
//!
//! `smoke [--seconds S] [--hang-seconds H] [--seed N] [TARGET...]` (default: every target,
//! 5 s each, hang limit 10 s, seed 1).

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use armkit_fuzz::{Target, TARGETS};

/// Largest mutated input [bytes].
const MAX_LEN: usize = 1 << 16;

/// Tokens of the formats (XML, JSON, TOML, CSV, OBJ, STL) and numbers at the edges.
const TOKENS: &[&[u8]] = &[
    b"<",
    b">",
    b"/>",
    b"\"",
    b"=",
    b"[",
    b"]",
    b"{",
    b"}",
    b",",
    b":",
    b"\n",
    b" ",
    b"-",
    b"0",
    b"1",
    b"-1",
    b"1e308",
    b"-1e308",
    b"1e-320",
    b"nan",
    b"inf",
    b"NaN",
    b"1e999",
    b"0.0",
    b"3.14159",
    b"-0",
    b"99999999999999999999",
    b"null",
    b"true",
    b"\"\"",
    b"<joint",
    b"<link",
    b"<origin xyz=\"",
    b"rpy=\"",
    b"<axis xyz=\"",
    b"<limit ",
    b"<mesh filename=\"",
    b"v ",
    b"f ",
    b"vn ",
    b"facet normal ",
    b"vertex ",
    b"endloop",
    b"solid",
    b"<float_array",
    b"<p>",
    b"count=\"",
    b"stride=\"",
    b"[[joint]]",
    b"\"waypoints\"",
    b"\"times\"",
    b"\"q\"",
    b"\"pose\"",
    b"\"matrix\"",
    b"\"box\"",
    b"\"half_extents\"",
    b"\"position\"",
    b"\"radius\"",
    b"\"goals\"",
    b"\"start\"",
];

/// xorshift64*: a small seeded generator (the run is reproducible from `--seed`).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in `0..n` (`n > 0`).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// One to eight random edits of `input`, `other` a second corpus entry to splice in.
fn mutate(rng: &mut Rng, input: &[u8], other: &[u8]) -> Vec<u8> {
    let mut v = input.to_vec();
    for _ in 0..1 + rng.below(8) {
        let at = |rng: &mut Rng, v: &Vec<u8>| rng.below(v.len() + 1);
        match rng.below(7) {
            0 if !v.is_empty() => {
                let i = rng.below(v.len());
                v[i] ^= 1 << rng.below(8);
            }
            1 if !v.is_empty() => {
                let i = rng.below(v.len());
                v[i] = rng.next() as u8;
            }
            2 => {
                let i = at(rng, &v);
                v.insert(i, rng.next() as u8);
            }
            3 if !v.is_empty() => {
                let i = rng.below(v.len());
                let n = 1 + rng.below((v.len() - i).min(64));
                v.drain(i..i + n);
            }
            4 if !v.is_empty() => {
                let i = rng.below(v.len());
                let n = 1 + rng.below((v.len() - i).min(256));
                let copy = v[i..i + n].to_vec();
                let j = at(rng, &v);
                v.splice(j..j, copy);
            }
            5 => {
                let t = TOKENS[rng.below(TOKENS.len())];
                let i = at(rng, &v);
                v.splice(i..i, t.iter().copied());
            }
            _ if !other.is_empty() => {
                let i = at(rng, &v);
                let j = rng.below(other.len());
                let n = 1 + rng.below((other.len() - j).min(1024));
                v.truncate(i);
                v.extend_from_slice(&other[j..j + n]);
            }
            _ => {}
        }
    }
    v.truncate(MAX_LEN);
    v
}

/// The corpus files of a target, in name order.
fn corpus(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|entries| entries.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    files.sort();
    files
        .into_iter()
        .filter_map(|p| std::fs::read(&p).ok().map(|bytes| (p, bytes)))
        .collect()
}

/// Outcome of one target's run.
#[derive(Default)]
struct Tally {
    replayed: usize,
    mutated: usize,
    failures: Vec<String>,
}

/// Runs one input; a panic or an input slower than `hang` is saved and recorded.
fn run_one(target: &Target, input: &[u8], hang: Duration, what: &str, tally: &mut Tally) {
    let t = Instant::now();
    let result = catch_unwind(AssertUnwindSafe(|| (target.run)(input)));
    let elapsed = t.elapsed();
    let failure = match result {
        Err(_) => Some("panic"),
        Ok(()) if elapsed > hang => Some("hang"),
        Ok(()) => None,
    };
    if let Some(kind) = failure {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("artifacts")
            .join(target.name);
        let file = dir.join(format!("smoke-{kind}-{}", tally.failures.len()));
        let saved = std::fs::create_dir_all(&dir)
            .and_then(|()| std::fs::write(&file, input))
            .map(|()| file.display().to_string())
            .unwrap_or_else(|e| format!("(not saved: {e})"));
        tally.failures.push(format!(
            "{kind} ({:.1} s) on {what}, input saved as {saved}",
            elapsed.as_secs_f64()
        ));
    }
}

fn main() -> ExitCode {
    let mut seconds = 5.0;
    let mut hang_seconds = 10.0;
    let mut seed = 1u64;
    let mut names = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |flag: &str| {
            args.next()
                .and_then(|v| v.parse::<f64>().ok())
                .filter(|v| v.is_finite() && *v >= 0.0)
                .unwrap_or_else(|| {
                    eprintln!("smoke: {flag} needs a non-negative number");
                    std::process::exit(2)
                })
        };
        match a.as_str() {
            "--seconds" => seconds = value("--seconds"),
            "--hang-seconds" => hang_seconds = value("--hang-seconds"),
            "--seed" => seed = value("--seed") as u64,
            name => names.push(name.to_string()),
        }
    }
    let targets: Vec<&Target> = if names.is_empty() {
        TARGETS.iter().collect()
    } else {
        let mut picked = Vec::new();
        for n in &names {
            match armkit_fuzz::target(n) {
                Some(t) => picked.push(t),
                None => {
                    eprintln!("smoke: no target {n:?}");
                    return ExitCode::from(2);
                }
            }
        }
        picked
    };
    // Panics are reported per input below; the default hook's message says where.
    let (budget, hang) = (
        Duration::from_secs_f64(seconds),
        Duration::from_secs_f64(hang_seconds),
    );
    let mut failed = false;
    for target in targets {
        let start = Instant::now();
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("corpus")
            .join(target.name);
        let entries = corpus(&dir);
        let mut tally = Tally::default();
        for (path, bytes) in &entries {
            run_one(target, bytes, hang, &path.display().to_string(), &mut tally);
            tally.replayed += 1;
        }
        let mut rng = Rng(seed ^ 0x9e37_79b9_7f4a_7c15 ^ target.name.len() as u64);
        while start.elapsed() < budget && !entries.is_empty() {
            let a = &entries[rng.below(entries.len())].1;
            let b = &entries[rng.below(entries.len())].1;
            let input = mutate(&mut rng, a, b);
            let what = format!("mutation {}", tally.mutated);
            run_one(target, &input, hang, &what, &mut tally);
            tally.mutated += 1;
        }
        println!(
            "{:14} {:4} corpus inputs, {:7} mutations, {:5.1} s{}",
            target.name,
            tally.replayed,
            tally.mutated,
            start.elapsed().as_secs_f64(),
            if tally.failures.is_empty() {
                ""
            } else {
                "  FAILED"
            }
        );
        for f in &tally.failures {
            println!("  {f}");
        }
        failed |= !tally.failures.is_empty() || entries.is_empty();
        if entries.is_empty() {
            println!("  no corpus in {}", dir.display());
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
