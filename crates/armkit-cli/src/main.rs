//! `armkit`: robot-arm kinematics, dynamics and planning from the command line. JSON results on
//! stdout; exit status 0 when the job was done, 1 when it could not be done (its JSON result,
//! if any, still on stdout), 2 for usage errors; messages on stderr.

use std::io::Write;
use std::process::ExitCode;

use armkit_cli::{exit_status, run, Cli, NotDone};
use clap::Parser;

// Counts each thread's heap allocations (for `armkit sim soak`'s report); memory comes from the
// system allocator.
#[global_allocator]
static GLOBAL: armkit::alloc_count::CountingAllocator = armkit::alloc_count::CountingAllocator;

fn print(value: &serde_json::Value) {
    let text = serde_json::to_string_pretty(value).expect("JSON values serialise");
    let _ = writeln!(std::io::stdout().lock(), "{text}");
}

fn main() -> ExitCode {
    // A closed pipe (`armkit demo | head`) ends the process quietly, as it ends `cat`, instead
    // of a panic in the next `println!`.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    match run(cli) {
        Ok(serde_json::Value::Null) => ExitCode::SUCCESS,
        Ok(value) => {
            print(&value);
            ExitCode::SUCCESS
        }
        Err(err) => {
            if let Some(not_done) = err.downcast_ref::<NotDone>() {
                print(&not_done.value);
            }
            eprintln!("error: {err:#}");
            ExitCode::from(exit_status(&err))
        }
    }
}
