//! Input files of the command line, run through the commands themselves in-process
//! (`armkit_cli::run`): `--cases` of fk, jacobian, ik, dynamics and collide, hand-eye pose
//! files (JSON and CSV), trajectory waypoints and MotionBenchMaker problem files.

use std::path::PathBuf;
use std::sync::OnceLock;

use armkit_cli::{run, Cli};
use clap::Parser;

use super::fixtures;
use crate::input::Bytes;

/// A directory of this process for the input files, with `meshes` linked to the fixtures'
/// meshes (collision cases name their meshes relative to the cases file). The planners'
/// table cache is kept there too, not in the user's cache directory.
fn scratch() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("armkit-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a scratch directory");
        let link = dir.join("meshes");
        if !link.exists() {
            std::os::unix::fs::symlink(fixtures().join("meshes"), &link).expect("linking meshes");
        }
        // Set before any other thread runs: the targets are called from one thread.
        std::env::set_var("ARMKIT_CACHE_DIR", dir.join("cache"));
        dir
    })
}

/// Writes `data` to the scratch file `name` and runs `armkit ARGS` with `{}` in an argument
/// replaced by its path. A command line clap refuses is a bug of the target, not of armkit.
fn run_with_file(data: &[u8], name: &str, args: &[&str]) {
    let path = scratch().join(name);
    std::fs::write(&path, data).expect("writing the input file");
    let path = path.to_string_lossy();
    let argv =
        std::iter::once("armkit".to_string()).chain(args.iter().map(|a| a.replace("{}", &path)));
    let cli = Cli::try_parse_from(argv).expect("the target's command line parses");
    let _ = run(cli);
}

/// A `--cases` file of one command (the first byte picks it and the robot).
pub fn cases(data: &[u8]) {
    let mut b = Bytes::new(data);
    let robot = ["ur5e", "panda", "rm65"][b.choose(3)];
    match b.choose(5) {
        0 => run_with_file(
            b.rest(),
            "cases.json",
            &["fk", "--robot", robot, "--cases", "{}"],
        ),
        1 => run_with_file(
            b.rest(),
            "cases.json",
            &["jacobian", "--robot", robot, "--cases", "{}"],
        ),
        2 => run_with_file(
            b.rest(),
            "cases.json",
            &["ik", "--robot", robot, "--all", "--cases", "{}"],
        ),
        3 => {
            let algorithm = ["rnea", "crba", "aba", "gravity", "nle", "coriolis"][b.choose(6)];
            run_with_file(
                b.rest(),
                "cases.json",
                &["dynamics", algorithm, "--robot", robot, "--cases", "{}"],
            )
        }
        _ => run_with_file(b.rest(), "cases.json", &["collide", "--cases", "{}"]),
    }
}

/// Options of a hand-eye run, from the first byte.
fn hand_eye_options(b: &mut Bytes) -> Vec<&'static str> {
    let flags = b.u8();
    let method = ["seed", "tsai", "park", "daniilidis", "refine"][(flags % 5) as usize];
    let mut args = vec!["--method", method];
    if flags & 0x10 != 0 {
        args.push("--robust");
    }
    if flags & 0x20 != 0 {
        args.push("--eye-to-hand");
    }
    args
}

/// A hand-eye pose file in JSON.
pub fn hand_eye_json(data: &[u8]) {
    let mut b = Bytes::new(data);
    let mut args = vec!["calibrate", "hand-eye", "--input", "{}"];
    args.extend(hand_eye_options(&mut b));
    run_with_file(b.rest(), "poses.json", &args);
}

/// A hand-eye pose file in CSV (fourteen columns per row).
pub fn hand_eye_csv(data: &[u8]) {
    let mut b = Bytes::new(data);
    let mut args = vec!["calibrate", "hand-eye", "--input", "{}"];
    args.extend(hand_eye_options(&mut b));
    run_with_file(b.rest(), "poses.csv", &args);
}

/// A waypoints file of `armkit traj` (the first byte picks the method), sampled to a file.
pub fn waypoints(data: &[u8]) {
    let mut b = Bytes::new(data);
    let method = [
        "natural",
        "clamped",
        "control-points",
        "quintic",
        "quartic",
        "optimal",
        "scurve",
    ][b.choose(7)];
    let rate = ["1000", "10", "1e-3"][b.choose(3)];
    let out = scratch().join("samples.csv");
    let out = out.to_string_lossy();
    run_with_file(
        b.rest(),
        "waypoints.json",
        &[
            "traj",
            "--method",
            method,
            "--waypoints",
            "{}",
            "--rate",
            rate,
            "-o",
            &out,
        ],
    );
}

/// A MotionBenchMaker problems file planned by `armkit bench plan` with a 10 ms budget per
/// problem (the first byte picks the planner and eight or sixteen lanes), on the spherized UR5 of the fixtures (mesh files resolve against the scratch
/// directory, where there are none).
pub fn mbm_problems(data: &[u8]) {
    let mut b = Bytes::new(data);
    let flags = b.u8();
    let planner = ["rrtconnect", "rrt", "rrtstar"][usize::from(flags % 3)];
    let width = if flags & 4 != 0 { "16" } else { "8" };
    let dir = fixtures().join("mbm");
    let urdf = dir.join("ur5_spherized.urdf");
    let srdf = dir.join("ur5.srdf");
    let (urdf, srdf) = (urdf.to_string_lossy(), srdf.to_string_lossy());
    run_with_file(
        b.rest(),
        "problems.json",
        &[
            "bench",
            "plan",
            "--robot",
            &urdf,
            "--srdf",
            &srdf,
            "--problems",
            "{}",
            "--planner",
            planner,
            "--batch-width",
            width,
            "--time-limit",
            "0.01",
            "--simplify",
        ],
    );
}
