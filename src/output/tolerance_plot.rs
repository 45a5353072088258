//! `tolerance --plot`: one histogram per response of the Monte Carlo samples, with the
//! first-order prediction drawn over it (the normal density of its mean and standard deviation,
//! scaled to the counts; for the residual its first-order root mean square as a line).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::font::{self, FAMILY};
use crate::analysis::tolerance::ResponseStudy;

const PANEL_PX: (u32, u32) = (700, 560);
const BINS: usize = 40;

/// One panel: its caption, the study, and whether the first-order spread is a normal density
/// (else a root mean square).
pub struct Panel<'a> {
    pub caption: &'a str,
    pub study: &'a ResponseStudy,
    pub normal: bool,
}

pub fn render_png(path: &Path, title: &str, panels: &[Panel<'_>]) -> Result<(), String> {
    font::ensure_registered()?;
    let size = (PANEL_PX.0 * panels.len() as u32, PANEL_PX.1);
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let body = root
        .titled(title, (FAMILY, 22))
        .map_err(|e| e.to_string())?;
    for (area, panel) in body.split_evenly((1, panels.len())).iter().zip(panels) {
        histogram(area, panel)?;
    }
    root.present().map_err(|e| e.to_string())
}

fn histogram<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel<'_>,
) -> Result<(), String> {
    let s = panel.study;
    let fo = s.first_order;
    let (mut lo, mut hi) = s
        .samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(*v), h.max(*v))
        });
    if panel.normal {
        lo = lo.min(fo.mean - 4.0 * fo.std);
        hi = hi.max(fo.mean + 4.0 * fo.std);
    } else {
        hi = hi.max(fo.std);
    }
    if hi <= lo {
        (lo, hi) = (lo - 0.5, lo + 0.5);
    }
    let width = (hi - lo) / BINS as f64;
    let mut counts = [0usize; BINS];
    for v in &s.samples {
        counts[(((v - lo) / width) as usize).min(BINS - 1)] += 1;
    }
    let n = s.samples.len() as f64;
    let density = |x: f64| {
        let z = (x - fo.mean) / fo.std;
        n * width * (-0.5 * z * z).exp() / (fo.std * (2.0 * std::f64::consts::PI).sqrt())
    };
    let peak_density = if panel.normal && fo.std > 0.0 {
        density(fo.mean)
    } else {
        0.0
    };
    let top = counts.iter().copied().max().unwrap_or(1) as f64;
    let top = 1.1 * top.max(peak_density).max(1.0);
    let mut chart = ChartBuilder::on(area)
        .caption(panel.caption, (FAMILY, 18))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(60)
        .build_cartesian_2d(lo..hi, 0.0..top)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .y_desc("samples per bin")
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 15))
        .x_labels(6)
        .draw()
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(counts.iter().enumerate().map(|(i, c)| {
            let x0 = lo + i as f64 * width;
            Rectangle::new(
                [(x0, 0.0), (x0 + width, *c as f64)],
                BLUE.mix(0.45).filled(),
            )
        }))
        .map_err(|e| e.to_string())?
        .label("Monte Carlo")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 16, y + 5)], BLUE.mix(0.45).filled()));
    let first_order: Vec<(f64, f64)> = if panel.normal && fo.std > 0.0 {
        (0..=200)
            .map(|k| {
                let x = lo + (hi - lo) * k as f64 / 200.0;
                (x, density(x))
            })
            .collect()
    } else {
        vec![(fo.std, 0.0), (fo.std, top)]
    };
    chart
        .draw_series(LineSeries::new(first_order, RED.stroke_width(2)))
        .map_err(|e| e.to_string())?
        .label(if panel.normal {
            "first order: normal of its mean and std"
        } else {
            "first-order RMS"
        })
        .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], RED.stroke_width(2)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FAMILY, 13))
        .draw()
        .map_err(|e| e.to_string())
}
