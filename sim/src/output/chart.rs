//! Line charts for learning curves: labelled axes with ticks, one line per series and a legend.

use font8x8::UnicodeFonts;

use super::image::RgbImage;

/// One line of a chart: its legend name, colour and one value per x step (`None` to skip).
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub colour: [u8; 3],
    pub values: Vec<Option<f64>>,
}

const W: i32 = 560;
const H: i32 = 340;
const LEFT: i32 = 64;
const RIGHT: i32 = 150;
const TOP: i32 = 30;
const BOTTOM: i32 = 44;

/// Writes `s` with its top-left corner at `(x, y)` in 8×8 glyphs.
fn text(img: &mut RgbImage, x: i32, y: i32, s: &str, colour: [u8; 3]) {
    for (k, ch) in s.chars().enumerate() {
        let Some(glyph) = font8x8::BASIC_FONTS.get(ch) else {
            continue;
        };
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                if bits & (1 << col) != 0 {
                    img.put(x + k as i32 * 8 + col, y + row as i32, colour);
                }
            }
        }
    }
}

fn line(img: &mut RgbImage, (x0, y0): (i32, i32), (x1, y1): (i32, i32), colour: [u8; 3]) {
    let steps = (x1 - x0).abs().max((y1 - y0).abs()).max(1);
    for s in 0..=steps {
        let (x, y) = (x0 + (x1 - x0) * s / steps, y0 + (y1 - y0) * s / steps);
        img.put(x, y, colour);
        img.put(x, y + 1, colour);
    }
}

/// A line chart of `series` over x = 1..=n (`x_label` below, `y_label` above the axis), the y
/// axis from 0 to the largest value.
pub fn line_chart(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> RgbImage {
    let mut img = RgbImage::filled(W as u32, H as u32, [255, 255, 255]);
    let black = [0, 0, 0];
    let n = series
        .iter()
        .map(|s| s.values.len())
        .max()
        .unwrap_or(0)
        .max(1);
    let top = series
        .iter()
        .flat_map(|s| s.values.iter().flatten())
        .fold(0.0f64, |a, &v| a.max(v))
        .max(1e-9);
    let (x_end, y_end) = (W - RIGHT, H - BOTTOM);
    line(&mut img, (LEFT, TOP), (LEFT, y_end), black);
    line(&mut img, (LEFT, y_end), (x_end, y_end), black);
    let px = |k: usize, v: f64| {
        let x = if n == 1 {
            (LEFT + x_end) / 2
        } else {
            LEFT + ((x_end - LEFT) as f64 * k as f64 / (n - 1) as f64) as i32
        };
        (
            x,
            y_end - ((y_end - TOP) as f64 * (v / top).clamp(0.0, 1.0)) as i32,
        )
    };
    for t in 0..=4 {
        let v = top * t as f64 / 4.0;
        let (_, y) = px(0, v);
        line(&mut img, (LEFT - 4, y), (LEFT, y), black);
        let label = format!("{v:.3}");
        text(
            &mut img,
            LEFT - 8 - 8 * label.len() as i32,
            y - 4,
            &label,
            black,
        );
    }
    for k in 0..n {
        if n <= 12 || k % n.div_ceil(12) == 0 || k + 1 == n {
            let (x, _) = px(k, 0.0);
            line(&mut img, (x, y_end), (x, y_end + 4), black);
            let label = (k + 1).to_string();
            text(
                &mut img,
                x - 4 * label.len() as i32,
                y_end + 8,
                &label,
                black,
            );
        }
    }
    text(&mut img, (W - 8 * title.len() as i32) / 2, 8, title, black);
    text(
        &mut img,
        (LEFT + x_end) / 2 - 4 * x_label.len() as i32,
        H - 16,
        x_label,
        black,
    );
    text(&mut img, 4, TOP - 16, y_label, black);
    for (i, s) in series.iter().enumerate() {
        let points: Vec<(i32, i32)> = s
            .values
            .iter()
            .enumerate()
            .filter_map(|(k, v)| v.map(|v| px(k, v)))
            .collect();
        for p in &points {
            for d in -2..=2 {
                line(&mut img, (p.0 - 2, p.1 + d), (p.0 + 2, p.1 + d), s.colour);
            }
        }
        for pair in points.windows(2) {
            line(&mut img, pair[0], pair[1], s.colour);
        }
        let y = TOP + 8 + 16 * i as i32;
        line(&mut img, (x_end + 12, y + 3), (x_end + 28, y + 3), s.colour);
        text(&mut img, x_end + 34, y, &s.name, black);
    }
    img
}

/// Charts one above the other in one picture (for curves in different units: loss above,
/// accuracy below).
pub fn stacked(charts: &[RgbImage]) -> RgbImage {
    let width = charts.iter().map(|c| c.width).max().unwrap_or(1);
    let height = charts.iter().map(|c| c.height).sum::<u32>().max(1);
    let mut out = RgbImage::filled(width, height, [255, 255, 255]);
    let mut top = 0usize;
    for c in charts {
        for y in 0..c.height as usize {
            let row = &c.pixels[y * c.width as usize * 3..(y + 1) * c.width as usize * 3];
            let at = ((top + y) * width as usize) * 3;
            out.pixels[at..at + row.len()].copy_from_slice(row);
        }
        top += c.height as usize;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chart_draws_each_series_in_its_colour_and_a_legend() {
        let red = [220, 40, 40];
        let img = line_chart(
            "t",
            "epoch",
            "loss",
            &[Series {
                name: "train loss".into(),
                colour: red,
                values: vec![Some(2.0), Some(1.0), None, Some(0.5)],
            }],
        );
        let reds = img.pixels.chunks(3).filter(|p| *p == red).count();
        assert!(reds > 100, "{reds} red pixels");
        let inks = img.pixels.chunks(3).filter(|p| *p == [0, 0, 0]).count();
        assert!(inks > 500, "axes and labels: {inks} black pixels");
    }
}
