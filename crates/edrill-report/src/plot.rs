//! Line charts: stacked panels sharing an x axis, drawn once for any plotters backend and
//! written as SVG or PNG. Text is laid out with the bundled DejaVu Sans (assets/, its licence
//! beside it), so no system fonts are needed for either format.
//!
//! A figure is a value that knows its size and draws itself on a plotters [`DrawingArea`] of
//! any [`DrawingBackend`] ([`Drawing`]); [`Drawing::svg`] and [`Drawing::png`] run the same
//! drawing code on the SVG and the bitmap backend.

use crate::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::Once;

static FONT: Once = Once::new();

/// A plotters error as this crate's.
pub(crate) fn draw_error(e: impl std::fmt::Display) -> Error {
    Error::Draw(e.to_string())
}

pub(crate) fn register_font() {
    FONT.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../assets/DejaVuSans.ttf"),
        );
    });
}

/// A figure that draws itself on any plotters backend.
pub trait Drawing {
    /// Width and height, px.
    fn size(&self) -> (u32, u32);

    /// Draw the figure on `root` (of [`Drawing::size`]), present it.
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()>;

    /// The figure as the text of an SVG.
    fn svg(&self) -> Result<String> {
        register_font();
        let mut svg = String::new();
        self.draw(SVGBackend::with_string(&mut svg, self.size()).into_drawing_area())?;
        Ok(svg)
    }

    /// The figure as an 8-bit RGB PNG file's bytes, its text rendered with the bundled font.
    fn png(&self) -> Result<Vec<u8>> {
        register_font();
        let (w, h) = self.size();
        let mut pixels = vec![0u8; 3 * w as usize * h as usize];
        self.draw(BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area())?;
        let mut bytes = Vec::new();
        let mut encoder = png::Encoder::new(&mut bytes, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(&pixels)?;
        writer.finish()?;
        Ok(bytes)
    }
}

/// One line.
pub struct Series {
    /// Its name in the legend.
    pub label: String,
    /// `(x, y)` in the units of the axes' labels.
    pub points: Vec<(f64, f64)>,
}

/// One panel: a y axis and its lines.
pub struct Panel {
    /// The y axis' label, with its unit.
    pub y_label: String,
    /// The y axis' span, when fixed (a state of charge over 0-100 %); else the data's.
    pub y_range: Option<(f64, f64)>,
    /// The lines, coloured in turn.
    pub series: Vec<Series>,
}

/// Stacked panels over a shared x axis, with a title: 900 px wide, 300 px a panel.
pub struct Figure {
    /// Above the panels.
    pub title: String,
    /// The shared x axis' label, with its unit.
    pub x_label: String,
    /// Top to bottom.
    pub panels: Vec<Panel>,
}

impl Figure {
    /// A figure of `panels` titled `title` over the x axis `x_label`.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, panels: Vec<Panel>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            panels,
        }
    }
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

impl Drawing for Figure {
    fn size(&self) -> (u32, u32) {
        (900, 60 + 300 * self.panels.len() as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(draw_error)?;
        let root = root
            .titled(&self.title, ("sans-serif", 22))
            .map_err(draw_error)?;
        let areas = root.split_evenly((self.panels.len(), 1));
        let (x_lo, x_hi) = range(
            self.panels
                .iter()
                .flat_map(|p| p.series.iter().flat_map(|s| s.points.iter().map(|p| p.0))),
        );
        for (area, panel) in areas.iter().zip(&self.panels) {
            let (y_lo, y_hi) = panel.y_range.unwrap_or_else(|| {
                range(
                    panel
                        .series
                        .iter()
                        .flat_map(|s| s.points.iter().map(|p| p.1)),
                )
            });
            let mut chart = ChartBuilder::on(area)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)
                .map_err(draw_error)?;
            chart
                .configure_mesh()
                .x_desc(self.x_label.as_str())
                .y_desc(panel.y_label.as_str())
                .draw()
                .map_err(draw_error)?;
            for (i, s) in panel.series.iter().enumerate() {
                let colour = COLOURS[i % COLOURS.len()];
                chart
                    .draw_series(LineSeries::new(
                        s.points.iter().copied(),
                        colour.stroke_width(2),
                    ))
                    .map_err(draw_error)?
                    .label(s.label.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(draw_error)?;
        }
        root.present().map_err(draw_error)?;
        Ok(())
    }
}
