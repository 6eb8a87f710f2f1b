//! SVG charts for experiment results (seed figures): lines, points and error bars on linear axes,
//! written as a standalone SVG document. Pure string building, used by the CLI and the app's exports.
//! Writing into a `String` cannot fail, so each `write!` result is dropped with `.ok()`.

use std::fmt::Write;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    Line,
    Points,
    /// Points with vertical error bars; each point's third value is the half-height.
    ErrorBars,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: String,
    pub style: Style,
    /// (x, y, error); error is ignored unless the style is `ErrorBars`.
    pub points: Vec<(f64, f64, f64)>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

/// The SVG document's size, px.
pub const WIDTH: f64 = 720.0;
pub const HEIGHT: f64 = 440.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 55.0;
const COLOURS: [&str; 4] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];

/// "Nice" tick spacing for a span: 1, 2 or 5 times a power of ten, about 6 ticks.
fn tick_step(span: f64) -> f64 {
    nice_step(span, 6.0)
}

/// "Nice" spacing that cuts `span` into about `parts`: 1, 2 or 5 times a power of ten (chart ticks, the 3D
/// view's grid).
pub fn nice_step(span: f64, parts: f64) -> f64 {
    let raw = (span / parts).max(f64::MIN_POSITIVE);
    let power = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|step| *step >= raw)
        .unwrap_or(10.0 * power)
}

/// A tick value with as many decimals as the step needs ("0.6", not "0.6000000000000001" or "-0").
fn tick_label(value: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let text = format!("{value:.decimals$}");
    if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        text.trim_start_matches('-').to_owned()
    } else {
        text
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

impl Chart {
    /// Data bounds over all finite points (with error bars), padded; a unit box when empty.
    fn bounds(&self) -> (f64, f64, f64, f64) {
        let mut b = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for series in &self.series {
            for &(x, y, e) in &series.points {
                if !(x.is_finite() && y.is_finite()) {
                    continue;
                }
                let e = if series.style == Style::ErrorBars && e.is_finite() {
                    e.abs()
                } else {
                    0.0
                };
                b = (b.0.min(x), b.1.max(x), b.2.min(y - e), b.3.max(y + e));
            }
        }
        if !b.0.is_finite() {
            return (0.0, 1.0, 0.0, 1.0);
        }
        let pad = |lo: f64, hi: f64| {
            let margin = if hi > lo {
                (hi - lo) * 0.05
            } else {
                lo.abs().max(1.0) * 0.05
            };
            (lo - margin, hi + margin)
        };
        let (x0, x1) = pad(b.0, b.1);
        let (y0, y1) = pad(b.2, b.3);
        (x0, x1, y0, y1)
    }

    pub fn to_svg(&self) -> String {
        let (x0, x1, y0, y1) = self.bounds();
        let plot_w = WIDTH - LEFT - RIGHT;
        let plot_h = HEIGHT - TOP - BOTTOM;
        let px = |x: f64| LEFT + (x - x0) / (x1 - x0) * plot_w;
        let py = |y: f64| TOP + (1.0 - (y - y0) / (y1 - y0)) * plot_h;
        let mut svg = String::new();
        write!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="12">"#
        ).ok();
        write!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#).ok();
        write!(
            svg,
            r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
            WIDTH / 2.0,
            escape(&self.title)
        )
        .ok();
        for (axis, (lo, hi)) in [(0, (x0, x1)), (1, (y0, y1))] {
            let step = tick_step(hi - lo);
            let mut tick = (lo / step).ceil() * step;
            while tick <= hi {
                let label = tick_label(tick, step);
                if axis == 0 {
                    let x = px(tick);
                    write!(
                        svg,
                        r##"<line x1="{x:.1}" y1="{TOP}" x2="{x:.1}" y2="{:.1}" stroke="#eee"/>"##,
                        TOP + plot_h
                    )
                    .ok();
                    write!(
                        svg,
                        r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle">{label}</text>"#,
                        TOP + plot_h + 16.0
                    )
                    .ok();
                } else {
                    let y = py(tick);
                    write!(
                        svg,
                        r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#eee"/>"##,
                        LEFT + plot_w
                    )
                    .ok();
                    write!(
                        svg,
                        r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{label}</text>"#,
                        LEFT - 6.0,
                        y + 4.0
                    )
                    .ok();
                }
                tick += step;
            }
        }
        write!(
            svg,
            r#"<rect x="{LEFT}" y="{TOP}" width="{plot_w}" height="{plot_h}" fill="none" stroke="black"/>"#
        )
        .ok();
        write!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            LEFT + plot_w / 2.0,
            HEIGHT - 12.0,
            escape(&self.x_label)
        )
        .ok();
        write!(
            svg,
            r#"<text transform="translate(16 {:.1}) rotate(-90)" text-anchor="middle">{}</text>"#,
            TOP + plot_h / 2.0,
            escape(&self.y_label)
        )
        .ok();
        let legend_h = 16.0 * self.series.len() as f64 + 6.0;
        write!(
            svg,
            r#"<rect x="{:.1}" y="{:.1}" width="260" height="{legend_h:.1}" fill="white" fill-opacity="0.85"/>"#,
            LEFT + 4.0,
            TOP + 3.0
        ).ok();
        for (index, series) in self.series.iter().enumerate() {
            let colour = COLOURS[index % COLOURS.len()];
            let finite = series
                .points
                .iter()
                .filter(|(x, y, _)| x.is_finite() && y.is_finite());
            match series.style {
                Style::Line => {
                    let points: Vec<String> = finite
                        .map(|&(x, y, _)| format!("{:.1},{:.1}", px(x), py(y)))
                        .collect();
                    write!(
                        svg,
                        r#"<polyline fill="none" stroke="{colour}" stroke-width="1.5" points="{}"/>"#,
                        points.join(" ")
                    )
                    .ok();
                }
                Style::Points | Style::ErrorBars => {
                    for &(x, y, e) in finite {
                        if series.style == Style::ErrorBars && e.is_finite() {
                            write!(
                                svg,
                                r#"<line x1="{0:.1}" y1="{1:.1}" x2="{0:.1}" y2="{2:.1}" stroke="{colour}"/>"#,
                                px(x),
                                py(y - e.abs()),
                                py(y + e.abs())
                            ).ok();
                        }
                        write!(
                            svg,
                            r#"<circle cx="{:.1}" cy="{:.1}" r="2.5" fill="{colour}"/>"#,
                            px(x),
                            py(y)
                        )
                        .ok();
                    }
                }
            }
            let legend_y = TOP + 16.0 + 16.0 * index as f64;
            write!(
                svg,
                r#"<rect x="{:.1}" y="{:.1}" width="10" height="10" fill="{colour}"/>"#,
                LEFT + 10.0,
                legend_y - 9.0
            )
            .ok();
            write!(
                svg,
                r#"<text x="{:.1}" y="{legend_y:.1}">{}</text>"#,
                LEFT + 26.0,
                escape(&series.name)
            )
            .ok();
        }
        svg.push_str("</svg>\n");
        svg
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_numbers() {
        assert_eq!(tick_step(1.0), 0.2);
        assert_eq!(tick_step(90.0), 20.0);
        assert_eq!(tick_step(0.03), 0.005);
        assert_eq!(tick_label(0.6000000000000001, 0.2), "0.6");
        assert_eq!(tick_label(-1e-17, 0.2), "0.0");
        assert_eq!(tick_label(40.0, 20.0), "40");
        assert_eq!(tick_label(0.015, 0.005), "0.015");
    }

    #[test]
    fn svg_has_every_series_and_no_nan() {
        let chart = Chart {
            title: "a < b".into(),
            x_label: "true distance (m)".into(),
            y_label: "measured (m)".into(),
            series: vec![
                Series {
                    name: "mean ± ΔD".into(),
                    style: Style::ErrorBars,
                    points: vec![(0.1, 0.1, 0.002), (0.2, 0.21, 0.003)],
                },
                Series {
                    name: "ideal".into(),
                    style: Style::Line,
                    points: vec![(0.1, 0.1, 0.0), (f64::NAN, 1.0, 0.0), (0.2, 0.2, 0.0)],
                },
            ],
        };
        let svg = chart.to_svg();
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        assert!(svg.contains("a &lt; b") && svg.contains("mean ± ΔD") && svg.contains("<polyline"));
        assert!(!svg.contains("NaN"));
        assert_eq!(svg.matches("<circle").count(), 2);
        assert!(
            Chart {
                series: vec![],
                ..chart
            }
            .to_svg()
            .contains("</svg>")
        );
    }
}
