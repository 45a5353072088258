//! `sweep --plot`: heat maps over the plane of two swept parameters — Ω_TRA of each design's
//! lowest feasible root and, with `--score`, its roll energy fraction — with designs that have no
//! feasible root masked in grey. Viridis colours, a colour bar per panel, the embedded font.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use crate::output::font::{self, FAMILY};
use crate::sweep::plane::Plane;

const PANEL_PX: (u32, u32) = (900, 760);
const MASKED: RGBColor = RGBColor(200, 200, 200);

/// Renders the plane to a PNG at `path` (the format is taken from the extension).
pub fn render_png(path: &Path, title: &str, plane: &Plane) -> Result<(), String> {
    font::ensure_registered()?;
    let mut panels = vec![("Ω_TRA of the lowest feasible root [Hz]", &plane.omega_hz)];
    if let Some(score) = &plane.score {
        panels.push(("Roll energy fraction of that root", score));
    }
    let size = (PANEL_PX.0 * panels.len() as u32, PANEL_PX.1);
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let body = root
        .titled(title, (FAMILY, 24))
        .map_err(|e| e.to_string())?;
    for (area, (caption, values)) in body.split_evenly((1, panels.len())).iter().zip(panels) {
        heat_map(area, caption, plane, values)?;
    }
    root.present().map_err(|e| e.to_string())
}

/// The range of the unmasked values; a flat field gets a unit-wide range so colours stay defined.
fn span(values: &[Option<f64>]) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    match (lo.is_finite(), hi > lo) {
        (false, _) => None,
        (true, true) => Some((lo, hi)),
        (true, false) => Some((lo - 0.5, lo + 0.5)),
    }
}

fn heat_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    plane: &Plane,
    values: &[Option<f64>],
) -> Result<(), String> {
    let (map_area, bar_area) = area.split_horizontally(area.dim_in_pixel().0 - 130);
    let (x_name, x_lo, x_hi, nx) = &plane.x;
    let (y_name, y_lo, y_hi, ny) = &plane.y;
    // Cells are centred on the grid points.
    let dx = (x_hi - x_lo) / (*nx - 1) as f64;
    let dy = (y_hi - y_lo) / (*ny - 1) as f64;
    let mut chart = ChartBuilder::on(&map_area)
        .caption(caption, (FAMILY, 20))
        .margin(12)
        .x_label_area_size(46)
        .y_label_area_size(64)
        .build_cartesian_2d(
            (x_lo - dx / 2.0)..(x_hi + dx / 2.0),
            (y_lo - dy / 2.0)..(y_hi + dy / 2.0),
        )
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_name.as_str())
        .y_desc(y_name.as_str())
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()
        .map_err(|e| e.to_string())?;
    let range = span(values);
    let cells = values.iter().enumerate().map(|(d, v)| {
        let (i, j) = (d as u64 / ny, d as u64 % ny);
        let (x, y) = (x_lo + i as f64 * dx, y_lo + j as f64 * dy);
        let colour = match (v, range) {
            (Some(v), Some((lo, hi))) => ViridisRGB::get_color_normalized(*v, lo, hi),
            _ => MASKED,
        };
        Rectangle::new(
            [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
            colour.filled(),
        )
    });
    chart.draw_series(cells).map_err(|e| e.to_string())?;
    colour_bar(&bar_area, range)
}

/// A vertical bar from the lowest (bottom) to the highest value, with the masked colour below.
fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    range: Option<(f64, f64)>,
) -> Result<(), String> {
    let (lo, hi) = range.unwrap_or((0.0, 1.0));
    // Enough decimals to tell the ticks apart: about three significant digits of the span.
    let decimals = (2.0 - (hi - lo).log10().floor()).max(0.0) as usize;
    let mut chart = ChartBuilder::on(area)
        .margin_top(50)
        .margin_bottom(90)
        .margin_right(8)
        .y_label_area_size(0)
        .right_y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style((FAMILY, 13))
        .y_label_formatter(&|v| format!("{v:.decimals$}"))
        .draw()
        .map_err(|e| e.to_string())?;
    let steps = 100;
    let step = (hi - lo) / steps as f64;
    chart
        .draw_series((0..steps).map(|k| {
            let v = lo + k as f64 * step;
            Rectangle::new(
                [(0.0, v), (1.0, v + step)],
                ViridisRGB::get_color_normalized(v + step / 2.0, lo, hi).filled(),
            )
        }))
        .map_err(|e| e.to_string())?;
    let legend_y = area.dim_in_pixel().1 as i32 - 60;
    area.draw(&Rectangle::new(
        [(10, legend_y), (30, legend_y + 16)],
        MASKED.filled(),
    ))
    .map_err(|e| e.to_string())?;
    area.draw(&Text::new(
        "no feasible root",
        (10, legend_y + 22),
        (FAMILY, 13).into_font(),
    ))
    .map_err(|e| e.to_string())?;
    Ok(())
}
