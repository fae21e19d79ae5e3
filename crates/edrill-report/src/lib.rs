//! The figures and the HTML report of edrill's studies: what a face draws, shared by the
//! command line (`--svg`, `--png`, `edrill report`) and Python (`edrill.report`), so that a
//! figure or the page is the same whichever face made it.
//!
//! - [`plot`]: line charts in stacked panels, drawn once for any plotters backend (SVG, PNG),
//!   with a bundled font;
//! - [`figures`]: the figures of the study's reports (profile, torque & drag, envelope,
//!   pullback, frac-out, the job's power, mast and state of charge);
//! - [`page`]: the job and every check on one self-contained HTML page.
//!
//! Physics is the model crate's, numbers the study's: this crate only draws and lays out. It
//! writes no file: the faces write what it returns.

#![deny(missing_docs)]

pub mod figures;
pub mod page;
pub mod plot;

pub use page::{Report, ReportFigure, report};

/// Why a figure or the page could not be made.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The study behind it refused or failed.
    #[error(transparent)]
    Study(#[from] edrill_study::Error),
    /// A part of the page could not be computed (its section says why).
    #[error("{0}")]
    NotComputed(String),
    /// plotters could not draw a figure.
    #[error("cannot draw the figure: {0}")]
    Draw(String),
    /// A PNG could not be encoded.
    #[error("cannot encode the PNG: {0}")]
    Png(#[from] png::EncodingError),
    /// The page's template could not be rendered.
    #[error("cannot render the page: {0}")]
    Template(#[from] minijinja::Error),
}

/// This crate's result.
pub type Result<T, E = Error> = std::result::Result<T, E>;
