//! Writers for [`Breakthrough`]s: CSV of the curve, a PNG with one or more curves on one time
//! axis, and a Markdown table with one column per curve (one model, or several side by side).

use crate::breakthrough::Breakthrough;
use crate::report::plots::{lines_png, PlotError, Series};
use std::fmt::Write as _;
use std::path::Path;

/// Writes `b`'s curve as `t_s,c_over_c0` lines (full precision).
pub fn write_csv(path: &Path, b: &Breakthrough) -> std::io::Result<()> {
    let mut s = String::from("t_s,c_over_c0\n");
    for [t, c] in &b.breakthrough {
        let _ = writeln!(s, "{t},{c}");
    }
    std::fs::write(path, s)
}

/// A time unit for an axis whose largest value is `t_max` seconds: (factor to divide by, name).
fn time_unit(t_max: f64) -> (f64, &'static str) {
    match t_max {
        t if t < 1e-3 => (1e-6, "µs"),
        t if t < 1.0 => (1e-3, "ms"),
        t if t < 600.0 => (1.0, "s"),
        t if t < 36_000.0 => (60.0, "min"),
        _ => (3600.0, "h"),
    }
}

/// The time axis of a breakthrough plot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeAxis {
    /// Seconds, in the unit that suits the longest curve.
    Seconds,
    /// Pore volumes t / (V/Q) of each curve's own sample: curves of models run at different
    /// speeds (the same Pe) on one axis.
    PoreVolumes,
}

/// The curves `(label, breakthrough)` on one plot: C/C₀ against `time`.
pub fn breakthrough_png(
    path: &Path,
    title: &str,
    curves: &[(&str, &Breakthrough)],
    time: TimeAxis,
) -> Result<(), PlotError> {
    let t_max = curves.iter().flat_map(|(_, b)| b.breakthrough.last().map(|p| p[0])).fold(0.0, f64::max);
    let (unit, name) = time_unit(t_max);
    let scale = |b: &Breakthrough| match time {
        TimeAxis::Seconds => unit,
        TimeAxis::PoreVolumes => b.expected_arrival_s,
    };
    let points: Vec<Vec<(f64, f64)>> =
        curves.iter().map(|(_, b)| b.breakthrough.iter().map(|&[t, c]| (t / scale(b), c)).collect()).collect();
    let label = match time {
        TimeAxis::Seconds => format!("time t ({name})"),
        TimeAxis::PoreVolumes => "pore volumes t / (V/Q) (–)".to_string(),
    };
    let series: Vec<Series> =
        curves.iter().zip(&points).map(|((label, _), pts)| Series { label, points: pts, line: true }).collect();
    let step = curves.iter().all(|(_, b)| b.injection == crate::breakthrough::Injection::Step);
    lines_png(path, title, &label, "outlet C/C0 (flux-weighted, –)", &series, step.then_some(1.05))
}

/// `x` in `{:.4e}` or "–" when absent.
fn opt(x: Option<f64>) -> String {
    x.map_or_else(|| "–".to_string(), |v| format!("{v:.4e}"))
}

/// A table row: the quantity's name and how to print it.
type Row = (&'static str, fn(&Breakthrough) -> String);

/// A Markdown table of the numbers of `curves`, one column per `(label, breakthrough)`,
/// then the notes (length scale definitions, undefined D_L).
pub fn markdown_table(curves: &[(&str, &Breakthrough)]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "| quantity | {} |", curves.iter().map(|(l, _)| *l).collect::<Vec<_>>().join(" | "));
    let _ = writeln!(s, "|---|{}", "---|".repeat(curves.len()));
    let rows: [Row; 15] = [
        ("injection", |b| b.injection.to_string()),
        ("Péclet number Pe = U ℓ / D_m", |b| opt(b.peclet)),
        ("length ℓ (m)", |b| format!("{:.4e}", b.length_scale.value_m)),
        ("D_m (m²/s)", |b| format!("{:.4e}", b.diffusivity_m2_s)),
        ("mean pore velocity U = Q L / V (m/s)", |b| format!("{:.4e}", b.velocity_m_s)),
        ("flow rate Q (m³/s)", |b| format!("{:.4e}", b.flow_rate_m3_s)),
        ("pore volume V (m³)", |b| format!("{:.4e}", b.pore_volume_m3)),
        ("V / Q (s)", |b| format!("{:.4e}", b.expected_arrival_s)),
        ("mean arrival t̄ (s)", |b| format!("{:.4e}", b.mean_arrival_s)),
        ("t̄ / (V/Q) − 1", |b| format!("{:+.3e}", b.arrival_balance)),
        ("variance σ² (s²)", |b| format!("{:.4e}", b.variance_s2)),
        ("D_L (m²/s)", |b| opt(b.dispersion_m2_s)),
        ("D_L / D_m", |b| opt(b.dispersion_over_diffusivity)),
        ("U L / D_L", |b| opt(b.column_peclet)),
        ("unrecovered fraction at the end", |b| format!("{:.2e}", b.unrecovered)),
    ];
    for (name, f) in rows {
        let _ = writeln!(s, "| {name} | {} |", curves.iter().map(|(_, b)| f(b)).collect::<Vec<_>>().join(" | "));
    }
    s.push('\n');
    for (label, b) in curves {
        let _ = writeln!(
            s,
            "- {label}: ℓ = {}; D_L by {}{}",
            b.length_scale.definition,
            b.dispersion_relation.formula(),
            b.dispersion_note.as_ref().map_or(String::new(), |n| format!("; {n}"))
        );
    }
    s
}
