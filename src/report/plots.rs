//! PNG plots (plotters, bitmap backend, bundled DejaVu Sans so no system font is needed).
//!
//! Every plot follows the same rules: ticks read at a glance ([`tick_label`]: `10`, `0.4`,
//! `1e-15`, never `1.000e1`), at most about six labels per axis so they never run together,
//! both axes named with their unit by the caller, the legend in a strip below the plot (never
//! over the data), and a dashed reference line at 1 where the y axis is a ratio
//! ([`ratio_log_log_png`]).

use plotters::coord::ranged1d::AsRangedCoord;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Plot size in pixels (width, height of the chart; the legend strip is added below).
const SIZE: (u32, u32) = (800, 500);
/// Height of one legend row (px).
const LEGEND_ROW: u32 = 24;
/// Tick labels per axis, at most.
const TICKS: usize = 6;

fn register_font() {
    REGISTER.call_once(|| {
        // The bundled font is valid; a failure would only lose labels, not the plot.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Why a plot could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("{path}: drawing failed: {message}")]
pub struct PlotError {
    /// Output file.
    pub path: String,
    /// What plotters said.
    pub message: String,
}

impl PlotError {
    /// The error for `path` from whatever plotters reported.
    fn at(path: &Path) -> impl Fn(&dyn std::fmt::Display) -> PlotError + '_ {
        move |e| PlotError { path: path.display().to_string(), message: e.to_string() }
    }
}

/// A chart over the coordinates `X` × `Y` on a backend `DB`, or what the backend reported.
type Chart<'a, DB, X, Y> = Result<
    ChartContext<'a, DB, Cartesian2d<<X as AsRangedCoord>::CoordDescType, <Y as AsRangedCoord>::CoordDescType>>,
    DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>,
>;

/// A chart on `area` with the shared caption, margin and label areas.
fn chart_on<'a, DB: DrawingBackend, X: AsRangedCoord, Y: AsRangedCoord>(
    area: &'a DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x: X,
    y: Y,
) -> Chart<'a, DB, X, Y> {
    ChartBuilder::on(area)
        .caption(title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x, y)
}

/// Draws a chart's mesh with the shared style: both axes named, at most `$ticks` labels each,
/// formatted by the two closures.
macro_rules! draw_mesh {
    ($chart:expr, ($x_label:expr, $y_label:expr), $ticks:expr, $x_fmt:expr, $y_fmt:expr) => {
        $chart
            .configure_mesh()
            .x_desc($x_label)
            .y_desc($y_label)
            .x_labels($ticks)
            .y_labels($ticks)
            .x_label_formatter($x_fmt)
            .y_label_formatter($y_fmt)
            .label_style(("sans-serif", 16))
            .draw()
    };
}

/// Draws one series (a line, or dots) on `chart` and its key (a line or a dot, then the label)
/// on `key` at `(x, y)` px, the key's left end and middle.
fn draw_series_with_key<DB: DrawingBackend, X, Y>(
    chart: &mut ChartContext<DB, Cartesian2d<X, Y>>,
    key: &DrawingArea<DB, plotters::coord::Shift>,
    series: &Series,
    points: Vec<(f64, f64)>,
    color: RGBAColor,
    (x, y): (i32, i32),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    if series.line {
        chart.draw_series(LineSeries::new(points, color.stroke_width(2)))?;
        key.draw(&PathElement::new(vec![(x, y), (x + 28, y)], color.stroke_width(2)))?;
    } else {
        chart.draw_series(points.into_iter().map(|p| Circle::new(p, 4, color.filled())))?;
        key.draw(&Circle::new((x + 14, y), 4, color.filled()))?;
    }
    key.draw(&Text::new(series.label.to_string(), (x + 35, y - 9), ("sans-serif", 16)))
}

/// A tick label: 0 as `0`; values from 1e-3 to below 1e5 in plain decimals with at most three
/// significant digits and no trailing zeros (`10`, `0.4`, `2.25`); others in short scientific
/// form (`1e-15`, `2.5e-12`, `3e6`).
pub fn tick_label(v: f64) -> String {
    fn trim(s: String) -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { "0".into() } else { v.to_string() };
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        return trim(format!("{v:.decimals$}"));
    }
    let mut e = a.log10().floor() as i32;
    let mut m = v / 10f64.powi(e);
    if (m.abs() * 100.0).round() >= 1000.0 {
        m /= 10.0;
        e += 1;
    }
    format!("{}e{e}", trim(format!("{m:.2}")))
}

/// Histogram of `values` (already in the unit `x_label` names) with `bins` equal bins, written
/// as a PNG; `y_label` names what is counted (e.g. `number of pores`). Non-finite values are
/// skipped.
pub fn histogram_png(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    values: &[f64],
    bins: usize,
) -> Result<(), PlotError> {
    register_font();
    let err = PlotError::at(path);
    let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let (lo, hi) = if v.is_empty() {
        (0.0, 1.0)
    } else if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    };
    let bins = bins.max(1);
    let width = (hi - lo) / bins as f64;
    let mut counts = vec![0u32; bins];
    for x in &v {
        let b = (((x - lo) / width) as usize).min(bins - 1);
        counts[b] += 1;
    }
    let ymax = counts.iter().copied().max().unwrap_or(1).max(1);
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = chart_on(&root, title, lo..hi, 0u32..ymax + ymax / 10 + 1).map_err(|e| err(&e))?;
    draw_mesh!(chart, (x_label, y_label), TICKS, &|x| tick_label(*x), &|n| n.to_string()).map_err(|e| err(&e))?;
    chart
        .draw_series(counts.iter().enumerate().map(|(i, &c)| {
            let x0 = lo + i as f64 * width;
            Rectangle::new([(x0, 0), (x0 + width, c)], BLUE.mix(0.6).filled())
        }))
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// One series of a [`log_log_png`] or [`lines_png`] plot.
#[derive(Clone)]
pub struct Series<'a> {
    /// Legend entry.
    pub label: &'a str,
    /// (x, y) points; those with a non-positive or non-finite coordinate are skipped.
    pub points: &'a [(f64, f64)],
    /// Joined by a line (else drawn as dots).
    pub line: bool,
}

/// Series on logarithmic x and y axes, written as a PNG with the legend below the plot.
pub fn log_log_png(path: &Path, title: &str, x_label: &str, y_label: &str, series: &[Series]) -> Result<(), PlotError> {
    log_log(path, title, (x_label, y_label), series, None)
}

/// [`log_log_png`] for a y axis that is a ratio (network over direct, model over exact): a
/// dashed line at y = 1, always inside the axis range, marks agreement.
pub fn ratio_log_log_png(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), PlotError> {
    log_log(path, title, (x_label, y_label), series, Some(1.0))
}

fn log_log(
    path: &Path,
    title: &str,
    (x_label, y_label): (&str, &str),
    series: &[Series],
    reference_y: Option<f64>,
) -> Result<(), PlotError> {
    register_font();
    let err = PlotError::at(path);
    let ok = |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite() && x > 0.0 && y > 0.0;
    let all: Vec<(f64, f64)> = series.iter().flat_map(|s| s.points.iter().copied().filter(ok)).collect();
    let range = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
        if lo.is_finite() && hi > lo {
            (lo / 1.5, hi * 1.5)
        } else if lo.is_finite() {
            (lo / 2.0, lo * 2.0)
        } else {
            (0.1, 10.0)
        }
    };
    let (x0, x1) = range(&mut all.iter().map(|p| p.0));
    let (y0, y1) = range(&mut all.iter().map(|p| p.1).chain(reference_y));
    let entries = series.len() + reference_y.is_some() as usize;
    let legend_height = LEGEND_ROW * entries as u32 + 10;
    let root = BitMapBackend::new(path, (SIZE.0, SIZE.1 + legend_height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (plot, legend) = root.split_vertically(SIZE.1);
    let mut chart = chart_on(&plot, title, log_axis(x0, x1), log_axis(y0, y1)).map_err(|e| err(&e))?;
    let ticks = |v: &f64| tick_label(*v);
    draw_mesh!(chart, (x_label, y_label), TICKS, &ticks, &ticks).map_err(|e| err(&e))?;
    let row = |i: usize| 5 + (LEGEND_ROW as i32) * i as i32 + LEGEND_ROW as i32 / 2;
    let text = |s: &str, i: usize| Text::new(s.to_string(), (95, row(i) - 9), ("sans-serif", 16));
    if let Some(r) = reference_y {
        let dashed = BLACK.mix(0.6).stroke_width(1);
        chart.draw_series(DashedLineSeries::new([(x0, r), (x1, r)], 8, 6, dashed)).map_err(|e| err(&e))?;
        legend.draw(&PathElement::new(vec![(60, row(0)), (72, row(0))], dashed)).map_err(|e| err(&e))?;
        legend.draw(&PathElement::new(vec![(78, row(0)), (88, row(0))], dashed)).map_err(|e| err(&e))?;
        legend.draw(&text(&format!("{} (agreement)", tick_label(r)), 0)).map_err(|e| err(&e))?;
    }
    let first = reference_y.is_some() as usize;
    for (i, s) in series.iter().enumerate() {
        let points = s.points.iter().copied().filter(ok).collect();
        let color = Palette99::pick(i).to_rgba();
        draw_series_with_key(&mut chart, &legend, s, points, color, (60, row(first + i))).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// A log axis over [lo, hi] labelled at [`log_ticks`], light mesh lines at 1 … 9 × 10ⁿ.
fn log_axis(lo: f64, hi: f64) -> plotters::coord::combinators::WithKeyPoints<LogCoord<f64>> {
    let light = (lo.log10().floor() as i32..=hi.log10().ceil() as i32)
        .flat_map(|n| (1..10).map(move |m| times_power_of_ten(m as f64, n)))
        .filter(|v| (lo..=hi).contains(v));
    (lo..hi).log_scale().with_key_points(log_ticks(lo, hi)).with_light_points(light)
}

/// Labelled ticks of a log axis over [lo, hi] (0 < lo < hi): 1, 2, 3, 5 and 7 × 10ⁿ while the
/// range spans under a decade (powers of ten alone would leave one label or none), 1, 2 and 5 × 10ⁿ
/// under two decades, else the powers of ten, every k-th so that there are at most [`TICKS`]; the
/// ends themselves where that leaves fewer than two.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (first, last) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let (mantissas, every): (&[f64], i32) = if hi / lo < 10.0 {
        (&[1.0, 2.0, 3.0, 5.0, 7.0], 1)
    } else if hi / lo < 100.0 {
        (&[1.0, 2.0, 5.0], 1)
    } else {
        (&[1.0], (((last - first) as f64) / TICKS as f64).ceil().max(1.0) as i32)
    };
    let ticks: Vec<f64> = (first..=last)
        .filter(|n| n.rem_euclid(every) == 0)
        .flat_map(|n| mantissas.iter().map(move |&m| times_power_of_ten(m, n)))
        .filter(|v| (lo..=hi).contains(v))
        .collect();
    if ticks.len() < 2 {
        return vec![lo, hi];
    }
    ticks
}

/// m × 10ⁿ rounded once (dividing by 10⁻ⁿ for n < 0, so that 3 × 10⁻¹ is the double nearest 0.3).
fn times_power_of_ten(m: f64, n: i32) -> f64 {
    if n < 0 {
        m / 10f64.powi(-n)
    } else {
        m * 10f64.powi(n)
    }
}

/// Decimals that tell ticks `step` apart on a linear axis (a "nice" plotters step is
/// 1, 2 or 5 × 10ⁿ): max(0, −n).
fn tick_decimals(range: f64) -> usize {
    let step = range / 8.0;
    if !(step.is_finite() && step > 0.0) {
        return 0;
    }
    (-step.log10().floor()).max(0.0) as usize
}

/// Series on linear x and y axes from 0, written as a 900×500 PNG with the legend in a panel
/// right of the plot (never over the data). Non-finite points are skipped; `y_max` fixes
/// the top of the y axis (else 5 % above the largest value).
pub fn lines_png(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    y_max: Option<f64>,
) -> Result<(), PlotError> {
    register_font();
    let err = PlotError::at(path);
    let ok = |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite();
    let all: Vec<(f64, f64)> = series.iter().flat_map(|s| s.points.iter().copied().filter(ok)).collect();
    let x1 = all.iter().map(|p| p.0).fold(0.0, f64::max);
    let x1 = if x1 > 0.0 { x1 } else { 1.0 };
    let y1 = y_max.unwrap_or_else(|| 1.05 * all.iter().map(|p| p.1).fold(0.0, f64::max));
    let y1 = if y1 > 0.0 { y1 } else { 1.0 };
    let y0 = all.iter().map(|p| p.1).fold(0.0, f64::min);
    let root = BitMapBackend::new(path, (900, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (plot, legend) = root.split_horizontally(690);
    let mut chart = chart_on(&plot, title, 0.0..x1, y0..y1).map_err(|e| err(&e))?;
    let (dx, dy) = (tick_decimals(x1), tick_decimals(y1 - y0));
    draw_mesh!(chart, (x_label, y_label), 8, &|x| format!("{x:.dx$}"), &|y| format!("{y:.dy$}"))
        .map_err(|e| err(&e))?;
    for (i, s) in series.iter().enumerate() {
        let points = s.points.iter().copied().filter(ok).collect();
        let color = Palette99::pick(i).to_rgba();
        draw_series_with_key(&mut chart, &legend, s, points, color, (5, 60 + 28 * i as i32)).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_read_at_a_glance() {
        let cases = [
            (0.0, "0"),
            (10.0, "10"),
            (0.4, "0.4"),
            (0.5, "0.5"),
            (2.25, "2.25"),
            (12.5, "12.5"),
            (100.0, "100"),
            (3179.0395, "3179"),
            (1e-15, "1e-15"),
            (2.5e-12, "2.5e-12"),
            (9.999e-4, "1e-3"),
            (3e6, "3e6"),
            (-0.25, "-0.25"),
        ];
        for (v, want) in cases {
            assert_eq!(tick_label(v), want, "{v}");
        }
    }

    /// Under a decade (a size ratio 0.15 … 1.2) there are labels between the powers of ten;
    /// over twenty decades at most `TICKS` + 1 of them.
    #[test]
    fn log_ticks_label_narrow_and_wide_ranges() {
        assert_eq!(log_ticks(0.13, 1.8), vec![0.2, 0.5, 1.0]);
        assert_eq!(log_ticks(0.19, 1.3), vec![0.2, 0.3, 0.5, 0.7, 1.0]);
        assert_eq!(log_ticks(0.5, 30.0), vec![0.5, 1.0, 2.0, 5.0, 10.0, 20.0]);
        assert_eq!(log_ticks(2.1, 4.9), vec![2.1, 4.9]);
        let wide = log_ticks(1e-18, 1e3);
        assert!(wide.len() >= 2 && wide.len() <= TICKS + 1, "{wide:?}");
    }

    #[test]
    fn plots_are_written() {
        let dir = tempfile::tempdir().unwrap();
        let pts = [(0.4, 0.9), (0.6, 1.2), (0.9, 1.05)];
        let s = [Series { label: "throats", points: &pts, line: false }];
        ratio_log_log_png(&dir.path().join("r.png"), "ratio", "size ratio (1)", "network / direct (1)", &s).unwrap();
        log_log_png(&dir.path().join("l.png"), "error", "time (s)", "error (1)", &s).unwrap();
        histogram_png(&dir.path().join("h.png"), "radii", "radius (µm)", "number of pores", &[1.0, 2.0, 2.5], 5)
            .unwrap();
        let curve = [(0.0, 0.0), (1.0, 0.5), (2.0, 0.9)];
        let both = [s[0].clone(), Series { label: "curve", points: &curve, line: true }];
        lines_png(&dir.path().join("c.png"), "breakthrough", "pore volumes (1)", "C/C0 (1)", &both, Some(1.0)).unwrap();
        for f in ["r.png", "l.png", "h.png", "c.png"] {
            assert!(std::fs::metadata(dir.path().join(f)).unwrap().len() > 1000, "{f}");
        }
    }
}
