//! `tractive calibrate FILE.toml [--out DIR]`.

use std::path::Path;
use std::process::ExitCode;

use crate::cli::commands::InvalidInput;
use crate::io::calibfile::{CalibFileError, load_calibration};
use crate::io::calibout::{soil_file_text, write_outputs};
use crate::io::registry::Registry;

/// Fits the calibration file and writes its outputs; exit 2 on a bad file or test.
pub fn calibrate(registry: &Registry, file: &Path, out: Option<&Path>) -> anyhow::Result<ExitCode> {
    let cf = load_calibration(registry, file).map_err(|e| match e {
        CalibFileError::Params(p) => anyhow::Error::from(p),
        other => InvalidInput(other.to_string()).into(),
    })?;
    let cal = calibration::calibrate(&cf.problem, &calibration::LmOptions::default())
        .map_err(|e| InvalidInput(format!("{}: {e}", file.display())))?;
    let out = out.map_or_else(
        || {
            crate::io::default_target_dir()
                .join("calibrations")
                .join(&cf.name)
        },
        Path::to_path_buf,
    );
    let written = write_outputs(&cf, &cal, &out)?;
    outln!("calibration {}: {}", cf.name, cal.verdict());
    for e in cal
        .estimates
        .iter()
        .filter(|e| e.role == calibration::Role::Fitted)
    {
        let se = e
            .std_error
            .map_or_else(|| "— (held)".to_owned(), |v| format!("{v:.3e}"));
        outln!(
            "  {:<22} {:>14.6e} ± {:<12} {:<10} identifiable: {}",
            e.parameter,
            e.value,
            se,
            e.unit,
            e.identifiable
        );
    }
    for w in &cal.warnings {
        outln!("  warning: {w}");
    }
    if let Err(why) = soil_file_text(&cf, &cal) {
        outln!("  {why}");
    }
    for p in written {
        outln!("wrote {}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}
