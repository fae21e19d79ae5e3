//! docs/TUTORIAL.md runs as written: every line of its ```sh blocks, in order, in an empty
//! folder, with the built binary for `edrill` (a `> FILE` redirection writes FILE there).

use std::path::PathBuf;
use std::process::Command;

#[test]
fn the_tutorial_runs_as_written() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("docs/TUTORIAL.md")).unwrap();
    let mut commands = Vec::new();
    let mut in_sh = false;
    for line in text.lines() {
        match line.trim() {
            "```sh" => in_sh = true,
            "```" => in_sh = false,
            l if in_sh && !l.is_empty() => commands.push(l.to_string()),
            _ => {}
        }
    }
    assert!(
        commands.len() >= 5,
        "the tutorial has its commands: {commands:?}"
    );
    let dir = std::env::temp_dir().join(format!("edrill-tutorial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for line in &commands {
        let (command, into) = match line.split_once(" > ") {
            Some((c, f)) => (c, Some(f.trim())),
            None => (line.as_str(), None),
        };
        let words: Vec<&str> = command.split_whitespace().collect();
        assert_eq!(words[0], "edrill", "a tutorial line runs edrill: {line}");
        let out = Command::new(env!("CARGO_BIN_EXE_edrill"))
            .args(&words[1..])
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{line}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        if let Some(file) = into {
            std::fs::write(dir.join(file), &out.stdout).unwrap();
        }
    }
    assert!(
        dir.join("crossing.html").exists(),
        "the tutorial ends with its report"
    );
}
