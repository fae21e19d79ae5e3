//! `edrill fmu [FILE] --out NAME.fmu`: the scenario's torsional and axial string as an FMI 2.0
//! co-simulation FMU ([`edrill_fmu`]): the model description with the scenario's start values,
//! the shared library built beside this binary, and the scenario itself, zipped.

use crate::output::write_file;
use anyhow::{Context, Result, bail};
use edrill_study::Study;
use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};

/// The shared library's file name, as cargo builds it beside `edrill`.
const LIBRARY: &str = "libedrill_fmu.so";

#[derive(clap::Args)]
#[command(
    after_help = "The FMU holds modelDescription.xml, binaries/linux64/edrill_fmu.so and resources/scenario.toml. Its variables, a Python (FMPy) example and how to use it in Simulink and OpenModelica: docs/FMU.md.\n\nExamples:\n  cargo build --release            # builds edrill and the FMU's library\n  target/release/edrill fmu --out string.fmu\n  edrill example blockage > blockage.toml\n  edrill fmu blockage.toml --out blockage.fmu"
)]
pub struct Args {
    /// Scenario file (TOML) with a reaming operation; default: the embedded `reaming-200m`.
    /// It must stand alone: the FMU carries this one file.
    pub file: Option<PathBuf>,
    /// The FMU to write (written whole or not at all).
    #[arg(long, value_name = "NAME.fmu")]
    pub out: PathBuf,
    /// The FMU's shared library; default: `libedrill_fmu.so` beside this binary, where
    /// `cargo build` puts it.
    #[arg(long, value_name = "FILE")]
    pub library: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    if !(cfg!(target_os = "linux") && cfg!(target_arch = "x86_64")) {
        bail!("edrill fmu packs the library for x86_64 Linux (FMI's linux64) only");
    }
    let (name, text) = match &args.file {
        Some(path) => (
            path.display().to_string(),
            std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?,
        ),
        None => {
            let e = edrill_scenario::example("reaming-200m").context("the embedded example")?;
            (e.name.to_string(), e.text.to_string())
        }
    };
    // Parsed alone, as the FMU will parse it: a scenario that names files beside it is refused.
    let study = Study::parse(&name, &text, None).with_context(|| {
        format!("{name}: the FMU carries this file alone, so it must not name other files")
    })?;
    super::warn(&study);
    let case = study.torsion_case()?;
    let library = match &args.library {
        Some(p) => p.clone(),
        None => beside_this_binary()?,
    };
    let binary = std::fs::read(&library).with_context(|| {
        format!(
            "cannot read the FMU's library {}: build it with `cargo build --release` (it builds \
             edrill and the library) or `cargo build --release -p edrill-fmu`, or name it with --library",
            library.display()
        )
    })?;
    let description = edrill_fmu::model_description(study.name(), &case);
    let mut zip = zip::ZipWriter::new(Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), description.as_bytes()),
        (
            format!("binaries/linux64/{}.so", edrill_fmu::MODEL_IDENTIFIER),
            &binary,
        ),
        ("resources/scenario.toml".into(), text.as_bytes()),
    ];
    for (entry, bytes) in entries {
        zip.start_file(entry.as_str(), options)?;
        zip.write_all(bytes)?;
    }
    let bytes = zip.finish()?.into_inner();
    write_file(&args.out, |w| Ok(w.write_all(&bytes)?))?;
    let count = |c| {
        edrill_fmu::variables::VARIABLES
            .iter()
            .filter(|v| v.causality == c)
            .count()
    };
    use edrill_fmu::variables::Causality;
    println!(
        "{}: FMI 2.0 co-simulation of {}: {} parameters, {} inputs, {} outputs ({:.1} MB, library {})",
        args.out.display(),
        study.name(),
        count(Causality::Parameter),
        count(Causality::Input),
        count(Causality::Output),
        bytes.len() as f64 / 1e6,
        library.display()
    );
    Ok(())
}

fn beside_this_binary() -> Result<PathBuf> {
    let exe = std::env::current_exe().context("cannot find where this edrill binary is")?;
    Ok(exe.parent().unwrap_or(Path::new(".")).join(LIBRARY))
}
