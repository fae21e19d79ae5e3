//! Hardening (issue 16): whatever the input or the output's fate, a located refusal or a clean
//! error, never a panic, a half-written file or a NaN.

mod common;
use common::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// A fresh folder for one test.
fn folder(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("edrill-harden-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The temporaries the atomic writes leave behind (none, once a command has ended).
fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".edrill-"))
        .collect()
}

/// A clean failure: exit code 2 (not 101), a message on stderr, no panic.
fn fails_cleanly(out: &Output, expected: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains(expected), "{err}");
}

fn to_dev_full(args: &[&str]) -> Option<Output> {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .ok()?;
    Some(
        Command::new(env!("CARGO_BIN_EXE_edrill"))
            .args(args)
            .stdout(Stdio::from(full))
            .output()
            .unwrap(),
    )
}

#[test]
fn a_full_stdout_ends_with_an_error_not_a_panic() {
    for args in [
        &["run"][..],
        &["torque-drag", "--json"],
        &["example", "pilot"],
    ] {
        let Some(out) = to_dev_full(args) else {
            eprintln!("no /dev/full here: skipped");
            return;
        };
        fails_cleanly(&out, "cannot write to stdout");
    }
}

#[test]
fn a_directory_in_the_way_leaves_the_previous_set_intact() {
    let dir = folder("out-set");
    std::fs::write(dir.join("power.csv"), "previous").unwrap();
    std::fs::write(dir.join("phases.csv"), "previous").unwrap();
    std::fs::create_dir(dir.join("mast.svg")).unwrap();
    let out = edrill(&["run", "--out", dir.to_str().unwrap()]);
    fails_cleanly(&out, "mast.svg: it is a directory");
    for file in ["power.csv", "phases.csv"] {
        assert_eq!(std::fs::read_to_string(dir.join(file)).unwrap(), "previous");
    }
    assert!(!dir.join("power.svg").exists());
    assert_eq!(leftovers(&dir), Vec::<String>::new());
}

#[test]
fn a_write_that_fails_names_its_path_and_leaves_the_previous_file() {
    let dir = folder("csv-dir");
    let csv = dir.join("td.csv");
    std::fs::write(&csv, "previous").unwrap();
    let svg = dir.join("td.svg");
    std::fs::create_dir(&svg).unwrap();
    let out = edrill(&["torque-drag", "--svg", svg.to_str().unwrap()]);
    fails_cleanly(&out, &format!("cannot write {}", svg.display()));
    // Into a folder that does not exist: the path is named too.
    let missing = dir.join("no-such-folder/td.csv");
    let out = edrill(&["torque-drag", "--csv", missing.to_str().unwrap()]);
    fails_cleanly(&out, &format!("cannot write {}", missing.display()));
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "previous");
    assert_eq!(leftovers(&dir), Vec::<String>::new());
}

/// Over a file-size limit (RLIMIT_FSIZE 4 kB, the CSV is larger), the write fails part way: the
/// previous file stays whole and no temporary is left.
#[cfg(unix)]
#[test]
fn a_file_size_limit_leaves_the_previous_file_whole() {
    use std::os::unix::process::CommandExt;
    let dir = folder("fsize");
    let csv = dir.join("td.csv");
    std::fs::write(&csv, "previous").unwrap();
    let mut command = Command::new(env!("CARGO_BIN_EXE_edrill"));
    command.args(["torque-drag", "--csv", csv.to_str().unwrap()]);
    // SAFETY: only async-signal-safe calls between fork and exec.
    unsafe {
        command.pre_exec(|| {
            let limit = libc::rlimit {
                rlim_cur: 4096,
                rlim_max: 4096,
            };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &limit) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let out = command.output().unwrap();
    fails_cleanly(&out, &format!("cannot write {}", csv.display()));
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "previous");
    assert_eq!(leftovers(&dir), Vec::<String>::new());
}
