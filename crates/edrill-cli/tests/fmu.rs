//! `edrill fmu` end to end: what the FMU holds (its model description with the scenario's start
//! values, the library, the scenario) and located refusals. FMPy's validation and simulation of
//! a real FMU are in scripts/check_fmu.py.

mod common;
use common::*;
use std::io::Read;

fn dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("edrill-fmu-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn entries(fmu: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    (0..zip.len())
        .map(|i| {
            let mut f = zip.by_index(i).unwrap();
            let mut bytes = Vec::new();
            f.read_to_end(&mut bytes).unwrap();
            (f.name().to_string(), bytes)
        })
        .collect()
}

#[test]
fn the_fmu_holds_its_description_library_and_scenario() {
    let library = dir().join("libfake.so");
    std::fs::write(&library, b"not a real library").unwrap();
    let blockage = dir().join("blockage.toml");
    let text = String::from_utf8(edrill(&["example", "blockage"]).stdout).unwrap();
    std::fs::write(&blockage, &text).unwrap();
    let fmu = dir().join("blockage.fmu");
    let out = edrill(&[
        "fmu",
        blockage.to_str().unwrap(),
        "--out",
        fmu.to_str().unwrap(),
        "--library",
        library.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(
        said.contains("14 parameters, 4 inputs, 12 outputs"),
        "{said}"
    );
    let files = entries(&fmu);
    let names: Vec<&str> = files.iter().map(|f| f.0.as_str()).collect();
    assert_eq!(
        names,
        [
            "modelDescription.xml",
            "binaries/linux64/edrill_fmu.so",
            "resources/scenario.toml"
        ]
    );
    assert_eq!(files[1].1, b"not a real library");
    assert_eq!(files[2].1, text.as_bytes());
    let xml = String::from_utf8(files[0].1.clone()).unwrap();
    assert!(xml.contains(r#"fmiVersion="2.0""#));
    assert!(xml.contains(r#"modelIdentifier="edrill_fmu""#));
    // The blockage's settings as start values: 90 s, friction 0.5 and no lubrication.
    assert!(xml.contains(r#"stopTime="90""#), "{xml}");
    for (name, start) in [("friction_factor", "0.5"), ("lubrication_factor", "1.0")] {
        let line = xml
            .lines()
            .find(|l| l.contains(&format!(r#"name="{name}""#)))
            .unwrap();
        assert!(line.contains(&format!(r#"start="{start}""#)), "{line}");
    }
    for unit in ["rad/s", "N.m", "m/s"] {
        assert!(xml.contains(&format!(r#"<Unit name="{unit}">"#)), "{unit}");
    }
}

#[test]
fn refusals_name_what_is_missing() {
    let fmu = dir().join("x.fmu");
    let out = edrill(&[
        "fmu",
        "--out",
        fmu.to_str().unwrap(),
        "--library",
        "/no/such.so",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("/no/such.so") && err.contains("cargo build --release"),
        "{err}"
    );
    assert!(!fmu.exists(), "nothing written");
    // A scenario that pushes a pilot: no reaming for the string to turn.
    let pilot = dir().join("pilot.toml");
    std::fs::write(&pilot, edrill(&["example", "pilot"]).stdout).unwrap();
    let out = edrill(&[
        "fmu",
        pilot.to_str().unwrap(),
        "--out",
        fmu.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(r#"operation.kind must be "pull", not "push""#),
        "{err}"
    );
    assert!(!fmu.exists());
}
