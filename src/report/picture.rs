//! The PNG plots of a run and of a track, drawn with plotters into an RGB buffer: axes with tick
//! labels and units, legends, a colour bar, and text set in the bundled font (`super::Typeset`),
//! so the bytes are the same on any machine.

use super::{Summary, Typeset};
use crate::runner::TraceRow;
use image::RgbImage;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use tracks::{GlobalCostMap, Track};

/// Pixels per metre of the map pictures (track and trajectory), on both axes.
const PX_PER_M: f64 = 16.0;
/// Margin around the track inside the axes, metres.
const MARGIN_M: f64 = 2.0;
/// Height of the title band, pixels.
const TITLE_PX: u32 = 34;
/// Gap between the title band and the top of the axes, pixels.
const TOP_PX: u32 = 10;
/// Width of the y axis with its tick labels and description, pixels.
const LEFT_PX: u32 = 64;
/// Height of the x axis with its tick labels and description, pixels.
const BOTTOM_PX: u32 = 50;
/// Space right of the axes (room for the last tick label), pixels.
const RIGHT_PX: u32 = 24;
/// Width of the trajectory's colour bar with its labels, pixels.
const BAR_PX: u32 = 110;
/// Size of the error plot, pixels.
const ERROR_PLOT_PX: (u32, u32) = (960, 620);

const WHITE_BG: RGBColor = RGBColor(255, 255, 255);
const GRASS: RGBColor = RGBColor(96, 128, 72);
const BARRIER: RGBColor = RGBColor(15, 15, 15);
const EDGE: RGBColor = RGBColor(90, 60, 30);
const CENTRELINE: RGBColor = RGBColor(245, 245, 210);
const CRASH: RGBColor = RGBColor(230, 0, 0);

/// One colour per lap (Tableau 10), repeated past ten laps.
const LAP_COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// A finished picture.
pub struct Canvas {
    /// The picture.
    pub image: RgbImage,
}

impl Canvas {
    /// The picture as PNG bytes.
    pub fn png_bytes(&self) -> Vec<u8> {
        let mut out = std::io::Cursor::new(Vec::new());
        self.image
            .write_to(&mut out, image::ImageFormat::Png)
            .expect("encoding a PNG in memory cannot fail");
        out.into_inner()
    }
}

type Chart<'a> = ChartContext<'a, Typeset<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
type DrawResult = Result<(), DrawingAreaErrorKind<<Typeset<'static> as DrawingBackend>::ErrorType>>;

/// Draws into a white `size` RGB buffer with `draw` and returns the picture.
fn render(
    size: (u32, u32),
    draw: impl FnOnce(DrawingArea<Typeset<'_>, plotters::coord::Shift>) -> DrawResult,
) -> Canvas {
    let mut buf = vec![255u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = Typeset::with_buffer(&mut buf, size).into_drawing_area();
        // NOTE: drawing into memory fails only on a font the bundle lacks, which is a broken
        // build that the picture tests catch.
        draw(root).expect("drawing a plot into memory with the bundled font");
    }
    Canvas {
        image: RgbImage::from_raw(size.0, size.1, buf).expect("the buffer has the image's size"),
    }
}

fn text(size: u32) -> TextStyle<'static> {
    ("sans-serif", size).into_font().color(&BLACK)
}

/// The map pictures' frame: metres on both axes at the same scale.
struct MapFrame {
    /// Map x at the left edge of the axes, m.
    x0: f64,
    /// Map y at the top edge of the axes, m.
    y1: f64,
    /// Size of the axes' inside, pixels.
    plot_px: (u32, u32),
}

impl MapFrame {
    fn for_track(track: &Track) -> Self {
        let b = track.centreline().bounds();
        let pad = MARGIN_M
            + track.centreline().max_width() / 2.0
            + track.spec().barrier.offset
            + track.spec().barrier.thickness;
        let (x0, y0, x1, y1) = (b[0] - pad, b[1] - pad, b[2] + pad, b[3] + pad);
        MapFrame {
            x0,
            y1,
            plot_px: (
                ((x1 - x0) * PX_PER_M).ceil() as u32,
                ((y1 - y0) * PX_PER_M).ceil() as u32,
            ),
        }
    }

    /// The x and y ranges that fill the axes at `PX_PER_M` exactly (equal aspect).
    fn ranges(&self) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
        let (w, h) = self.plot_px;
        (
            self.x0..self.x0 + w as f64 / PX_PER_M,
            self.y1 - h as f64 / PX_PER_M..self.y1,
        )
    }

    /// Width of the area the axes are built in.
    fn chart_w(&self) -> u32 {
        LEFT_PX + self.plot_px.0 + RIGHT_PX
    }

    /// Size of the whole picture with `extra_w` pixels on the right.
    fn size(&self, extra_w: u32) -> (u32, u32) {
        (
            self.chart_w() + extra_w,
            TITLE_PX + TOP_PX + self.plot_px.1 + BOTTOM_PX,
        )
    }
}

/// Builds the map axes in `area` (title band already taken off) and draws the track on them.
fn track_chart<'a>(
    area: &DrawingArea<Typeset<'a>, plotters::coord::Shift>,
    frame: &MapFrame,
    track: &Track,
) -> Result<Chart<'a>, DrawingAreaErrorKind<<Typeset<'a> as DrawingBackend>::ErrorType>> {
    let (xr, yr) = frame.ranges();
    let mut chart = ChartBuilder::on(area)
        .margin_top(TOP_PX)
        .margin_right(RIGHT_PX)
        .x_label_area_size(BOTTOM_PX)
        .y_label_area_size(LEFT_PX)
        .build_cartesian_2d(xr.clone(), yr.clone())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style(text(14))
        .axis_desc_style(text(15))
        .draw()?;
    // The schematic cost map as shading (dark on the centreline, light towards the edge, grass
    // beyond): the map the controller plans on, one pixel at a time.
    let map = GlobalCostMap::from_track(track);
    let pixels = chart.plotting_area().strip_coord_spec();
    let (w, h) = pixels.dim_in_pixel();
    for py in 0..h {
        for px in 0..w {
            let x = xr.start + (px as f64 + 0.5) / PX_PER_M;
            let y = yr.end - (py as f64 + 0.5) / PX_PER_M;
            let cost = map.value(x, y);
            let c = if cost >= 1.0 {
                GRASS
            } else {
                let k = cost.clamp(0.0, 1.0);
                RGBColor(
                    (150.0 + 80.0 * k) as u8,
                    (110.0 + 80.0 * k) as u8,
                    (70.0 + 80.0 * k) as u8,
                )
            };
            pixels.draw_pixel((px as i32, py as i32), &c)?;
        }
    }
    let c = track.centreline();
    let n = (c.length() / 0.1).ceil() as usize;
    let at = |s: f64, d: f64| {
        let p = c.point_at(s);
        let t = c.tangent_at(s);
        (p[0] - t[1] * d, p[1] + t[0] * d)
    };
    let ring = |d: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
        (0..=n)
            .map(|i| {
                let s = c.length() * i as f64 / n as f64;
                at(s, d(s))
            })
            .collect()
    };
    // Each barrier as a band of quads from its inner face to its outer one (a wide polyline's
    // joints would be ragged at this sampling).
    let barrier = track.spec().barrier.clone();
    for (k, side) in [-1.0, 1.0].into_iter().enumerate() {
        let inner = ring(&|s| track.barrier_distance_at(s) * side);
        let outer = ring(&|s| (track.barrier_distance_at(s) + barrier.thickness) * side);
        let series = chart.draw_series((0..n).map(|i| {
            Polygon::new(
                vec![inner[i], inner[i + 1], outer[i + 1], outer[i]],
                BARRIER.filled(),
            )
        }))?;
        if k == 0 {
            series
                .label("barrier")
                .legend(|(x, y)| Rectangle::new([(x, y - 3), (x + 20, y + 3)], BARRIER.filled()));
        }
    }
    for (k, side) in [-1.0, 1.0].into_iter().enumerate() {
        let line = ring(&|s| c.width_at(s) / 2.0 * side);
        let series = chart.draw_series(std::iter::once(PathElement::new(line, EDGE)))?;
        if k == 0 {
            series
                .label("track edge")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], EDGE));
        }
    }
    // The centreline dashed: 1 m on, 1 m off.
    let dashes = (c.length() / 2.0).floor() as usize;
    chart
        .draw_series((0..dashes).map(|i| {
            let s = 2.0 * i as f64;
            PathElement::new(
                vec![at(s, 0.0), at(s + 0.5, 0.0), at(s + 1.0, 0.0)],
                CENTRELINE.stroke_width(2),
            )
        }))?
        .label("centreline")
        .legend(|(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (8, 0)], CENTRELINE.stroke_width(2))
                + PathElement::new(vec![(12, 0), (20, 0)], CENTRELINE.stroke_width(2))
        });
    let s = track.start_s();
    let half = c.width_at(s) / 2.0;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![at(s, -half), at(s, half)],
            WHITE_BG.stroke_width(4),
        )))?
        .label("start/finish")
        .legend(|(x, y)| {
            EmptyElement::at((x, y))
                + Rectangle::new([(0, -4), (20, 4)], WHITE_BG.filled())
                + Rectangle::new([(0, -4), (20, 4)], BLACK)
        });
    Ok(chart)
}

fn draw_legend(chart: &mut Chart<'_>) -> DrawResult {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(text(13))
        .background_style(WHITE_BG.mix(0.85))
        .border_style(BLACK)
        .draw()
}

/// Draws the track: the schematic cost map as shading (dark on the centreline, light towards the
/// edge), grass beyond, the barriers in black, the track's edges, the centreline dashed and the
/// start/finish line in white, on axes in metres at one scale (16 px a metre), with a legend.
pub fn draw_track(track: &Track) -> Canvas {
    let frame = MapFrame::for_track(track);
    let title = format!(
        "track {}: {:.1} m of centreline, width {:.2} to {:.2} m",
        track.name(),
        track.centreline().length(),
        track.centreline().min_width(),
        track.centreline().max_width()
    );
    render(frame.size(0), |root| {
        let (top, body) = root.split_vertically(TITLE_PX);
        top.titled(&title, text(18))?;
        let mut chart = track_chart(&body, &frame, track)?;
        draw_legend(&mut chart)
    })
}

/// A colour map from slow (dark blue) to fast (dark red), "turbo"-like; `f` in 0..1.
fn speed_colour(f: f64) -> RGBColor {
    let f = f.clamp(0.0, 1.0);
    let stops = [
        (0.0, [48, 18, 59]),
        (0.25, [40, 150, 240]),
        (0.5, [60, 230, 110]),
        (0.75, [250, 190, 40]),
        (1.0, [180, 20, 10]),
    ];
    for w in stops.windows(2) {
        let ((a, ca), (b, cb)) = (w[0], w[1]);
        if f <= b {
            let t = (f - a) / (b - a);
            let [r, g, b] =
                [0, 1, 2].map(|i| (ca[i] as f64 + t * (cb[i] as f64 - ca[i] as f64)) as u8);
            return RGBColor(r, g, b);
        }
    }
    RGBColor(180, 20, 10)
}

/// The top of the speed scale: the top speed rounded up to a whole m/s (at least 1).
fn speed_scale(summary: &Summary) -> f64 {
    summary.top_speed_mps.ceil().max(1.0)
}

/// Draws a run: the track as `draw_track` does, the path coloured by speed with a colour bar in
/// m/s, where the run started and ended, and a numbered red cross at each crash; the title names
/// the scenario and each lap's time.
pub fn draw_trajectory(track: &Track, trace: &[TraceRow], summary: &Summary) -> Canvas {
    let frame = MapFrame::for_track(track);
    let laps = if summary.lap_times_s.is_empty() {
        "no lap completed".to_string()
    } else {
        let times: Vec<String> = summary
            .lap_times_s
            .iter()
            .map(|t| format!("{t:.2}"))
            .collect();
        format!("laps {} s", times.join(" / "))
    };
    let title = format!("{} on {}: {laps}", summary.scenario, summary.track);
    let top = speed_scale(summary);
    render(frame.size(BAR_PX), |root| {
        let (band, body) = root.split_vertically(TITLE_PX);
        band.titled(&title, text(18))?;
        let (left, bar) = body.split_horizontally(frame.chart_w());
        let mut chart = track_chart(&left, &frame, track)?;
        chart.draw_series(trace.windows(2).map(|p| {
            PathElement::new(
                vec![(p[0].x, p[0].y), (p[1].x, p[1].y)],
                speed_colour(p[1].speed / top).stroke_width(3),
            )
        }))?;
        if let (Some(first), Some(last)) = (trace.first(), trace.last()) {
            chart
                .draw_series(std::iter::once(Circle::new(
                    (first.x, first.y),
                    5,
                    BLACK.filled(),
                )))?
                .label("run start")
                .legend(|(x, y)| Circle::new((x + 10, y), 5, BLACK.filled()));
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((last.x, last.y))
                        + Rectangle::new([(-5, -5), (5, 5)], BLACK.stroke_width(2)),
                ))?
                .label("run end")
                .legend(|(x, y)| Rectangle::new([(x + 5, y - 5), (x + 15, y + 5)], BLACK));
        }
        if !summary.crashes.is_empty() {
            chart
                .draw_series(summary.crashes.iter().enumerate().map(|(k, c)| {
                    EmptyElement::at((c.x_m, c.y_m))
                        + Cross::new((0, 0), 7, CRASH.stroke_width(3))
                        + Text::new(format!("{}", k + 1), (9, -18), text(15).color(&CRASH))
                }))?
                .label("crash (numbered)")
                .legend(|(x, y)| Cross::new((x + 10, y), 6, CRASH.stroke_width(3)));
        }
        draw_legend(&mut chart)?;
        // The colour bar: speed in m/s, the same map as the path.
        let mut scale = ChartBuilder::on(&bar)
            .margin_top(TOP_PX)
            .margin_bottom(BOTTOM_PX)
            .margin_left(8)
            .right_y_label_area_size(BAR_PX - 8 - 24)
            .build_cartesian_2d(0.0..1.0, 0.0..top)?;
        scale
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc("speed (m/s)")
            .label_style(text(14))
            .axis_desc_style(text(15))
            .draw()?;
        let steps = 256;
        scale.draw_series((0..steps).map(|i| {
            let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
            Rectangle::new(
                [(0.0, a * top), (1.0, b * top)],
                speed_colour((a + b) / 2.0).filled(),
            )
        }))?;
        scale.draw_series(std::iter::once(Rectangle::new(
            [(0.0, 0.0), (1.0, top)],
            BLACK,
        )))?;
        Ok(())
    })
}

/// An error sample: (time s, progress m, position error m, heading error deg).
type Sample = (f64, f64, f64, f64);

/// The lap (0-based: laps completed before it) at time `t`, from the trace's (time, laps
/// completed) pairs in time order.
fn lap_of(laps_at: &[(f64, usize)], t: f64) -> usize {
    let k = laps_at.partition_point(|r| r.0 <= t);
    laps_at.get(k.saturating_sub(1)).map_or(0, |r| r.1)
}

/// The samples of one lap as lines, broken where the progress wraps past s = 0.
fn lap_lines(
    samples: &[Sample],
    length: f64,
    value: impl Fn(&Sample) -> f64,
) -> Vec<Vec<(f64, f64)>> {
    let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut last_s: Option<f64> = None;
    for p in samples {
        let wrapped = last_s.is_some_and(|s| (p.1 - s).abs() > length / 2.0);
        if wrapped || lines.is_empty() {
            lines.push(Vec::new());
        }
        lines
            .last_mut()
            .expect("pushed above")
            .push((p.1, value(p)));
        last_s = Some(p.1);
    }
    lines
}

/// The estimate's error against track progress, as in the paper's error plots: position error
/// (m, top) and heading error (degrees, bottom) against the track's progress coordinate s (m,
/// 0 to the track's length), one colour per lap with a legend, and the start/finish line dashed.
/// `samples` are `(time s, progress m, position error m, heading error deg)`; the lap of each
/// comes from the trace's lap count at its time.
pub fn draw_error_plot(track: &Track, trace: &[TraceRow], samples: &[Sample]) -> Canvas {
    let length = track.centreline().length();
    let laps_at: Vec<(f64, usize)> = trace.iter().map(|r| (r.t, r.lap)).collect();
    let mut laps: Vec<(usize, Vec<Sample>)> = Vec::new();
    for &p in samples {
        let lap = lap_of(&laps_at, p.0);
        match laps.last_mut() {
            Some((l, v)) if *l == lap => v.push(p),
            _ => laps.push((lap, vec![p])),
        }
    }
    let top_pos = samples.iter().map(|s| s.2).fold(0.0f64, f64::max);
    let top_head = samples.iter().map(|s| s.3).fold(0.0f64, f64::max);
    let panels = [
        (
            "position error (m)",
            (top_pos * 1.05).max(0.5),
            (|p: &Sample| p.2) as fn(&Sample) -> f64,
        ),
        (
            "heading error (deg)",
            (top_head * 1.05).max(5.0),
            |p: &Sample| p.3,
        ),
    ];
    let title = if samples.is_empty() {
        "Estimator error: no estimate in this run".to_string()
    } else {
        format!(
            "Estimator error against track progress ({} laps shown)",
            laps.len()
        )
    };
    render(ERROR_PLOT_PX, |root| {
        let (band, body) = root.split_vertically(TITLE_PX);
        band.titled(&title, text(18))?;
        let (upper, lower) = body.split_vertically((ERROR_PLOT_PX.1 - TITLE_PX) * 55 / 100);
        for (k, (area, (y_desc, y_top, value))) in [upper, lower].iter().zip(panels).enumerate() {
            let mut chart = ChartBuilder::on(area)
                .margin_top(TOP_PX)
                .margin_right(RIGHT_PX)
                .x_label_area_size(BOTTOM_PX)
                .y_label_area_size(LEFT_PX)
                .build_cartesian_2d(0.0..length, 0.0..y_top)?;
            chart
                .configure_mesh()
                .x_desc("track progress s (m)")
                .y_desc(y_desc)
                .label_style(text(14))
                .axis_desc_style(text(15))
                .light_line_style(RGBColor(235, 235, 235))
                .bold_line_style(RGBColor(200, 200, 200))
                .draw()?;
            let s0 = track.start_s();
            let series = chart.draw_series(DashedLineSeries::new(
                [(s0, 0.0), (s0, y_top)],
                6,
                4,
                BLACK.stroke_width(1),
            ))?;
            if k == 0 {
                series.label("start/finish").legend(|(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (8, 0)], BLACK)
                        + PathElement::new(vec![(12, 0), (20, 0)], BLACK)
                });
            }
            for (lap, points) in &laps {
                let colour = LAP_COLOURS[lap % LAP_COLOURS.len()];
                for (i, line) in lap_lines(points, length, value).into_iter().enumerate() {
                    let series =
                        chart.draw_series(LineSeries::new(line, colour.stroke_width(2)))?;
                    if k == 0 && i == 0 {
                        series
                            .label(format!("lap {}", lap + 1))
                            .legend(move |(x, y)| {
                                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                            });
                    }
                }
            }
            if k == 0 {
                draw_legend(&mut chart)?;
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_axes_keep_one_scale_on_both_axes() {
        let track = Track::load(concat!(env!("CARGO_MANIFEST_DIR"), "/tracks/oval.yaml")).unwrap();
        let frame = MapFrame::for_track(&track);
        let size = frame.size(0);
        let mut buf = vec![0u8; size.0 as usize * size.1 as usize * 3];
        let root = Typeset::with_buffer(&mut buf, size).into_drawing_area();
        let (_, body) = root.split_vertically(TITLE_PX);
        let chart = track_chart(&body, &frame, &track).unwrap();
        assert_eq!(chart.plotting_area().dim_in_pixel(), frame.plot_px);
        let (xr, yr) = frame.ranges();
        let sx = frame.plot_px.0 as f64 / (xr.end - xr.start);
        let sy = frame.plot_px.1 as f64 / (yr.end - yr.start);
        assert!((sx - PX_PER_M).abs() < 1e-9 && (sy - PX_PER_M).abs() < 1e-9);
    }

    #[test]
    fn samples_take_the_lap_of_the_trace_at_their_time() {
        let trace = [(0.0, 0), (1.0, 0), (2.0, 1), (3.0, 2)];
        assert_eq!(lap_of(&trace, 0.5), 0);
        assert_eq!(lap_of(&trace, 2.0), 1);
        assert_eq!(lap_of(&trace, 2.9), 1);
        assert_eq!(lap_of(&trace, 9.0), 2);
    }

    #[test]
    fn a_lap_line_breaks_where_progress_wraps() {
        let p = |s: f64| (0.0, s, 1.0, 1.0);
        let lines = lap_lines(&[p(98.0), p(99.5), p(0.5), p(2.0)], 100.0, |q| q.2);
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].len(), 2);
        assert_eq!(lines[1][0], (0.5, 1.0));
    }
}
