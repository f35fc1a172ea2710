//! Line charts for learning curves, drawn with plotters: a title, labelled axes with tick
//! values, a light grid, one line (with markers) per series and a legend, text in the bundled
//! DejaVu Sans (`assets/fonts`).

use std::sync::Once;

use plotters::prelude::*;

use super::image::RgbImage;

/// One line of a chart: its legend name, colour and one value per x step (`None` to skip).
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub colour: [u8; 3],
    pub values: Vec<Option<f64>>,
}

/// Chart size in pixels.
const W: u32 = 640;
const H: u32 = 360;
/// The font family the bundled font is registered under.
const FONT: &str = "sans-serif";
const FONT_BYTES: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font with plotters, once per process.
fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font (the tests draw text with it).
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES);
    });
}

/// A line chart of `series` over x = 1..=n (epochs), titled `title`, with `x_label` and
/// `y_label` on the axes; the y axis runs from 0 to a little above the largest value.
pub fn line_chart(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> RgbImage {
    register_font();
    let mut pixels = vec![255u8; (W * H * 3) as usize];
    // Drawing into a memory buffer with a registered font has no way to fail but a bad font,
    // which the tests rule out; a failure leaves what was drawn.
    let _ = draw(&mut pixels, title, x_label, y_label, series);
    RgbImage {
        width: W,
        height: H,
        pixels,
    }
}

fn draw(
    pixels: &mut [u8],
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), Box<dyn std::error::Error>> {
    let n = series.iter().map(|s| s.values.len()).max().unwrap_or(0).max(1) as i32;
    let top = series
        .iter()
        .flat_map(|s| s.values.iter().flatten())
        .fold(0.0f64, |a, &v| a.max(v))
        .max(1e-9);
    let root = BitMapBackend::with_buffer(pixels, (W, H)).into_drawing_area();
    root.fill(&WHITE)?;
    // One x step on each side of a single point, so that it sits inside the axes.
    let (x0, x1) = if n == 1 { (0, 2) } else { (1, n) };
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FONT, 17))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, 0f64..top * 1.08)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels((n as usize).min(12))
        .y_labels(6)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .light_line_style(RGBColor(236, 236, 236))
        .bold_line_style(RGBColor(214, 214, 214))
        .draw()?;
    for s in series {
        let colour = RGBColor(s.colour[0], s.colour[1], s.colour[2]);
        let points: Vec<(i32, f64)> = s
            .values
            .iter()
            .enumerate()
            .filter_map(|(k, v)| v.map(|v| (k as i32 + 1, v)))
            .collect();
        chart
            .draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))?
            .label(s.name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], colour.stroke_width(2)));
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .label_font((FONT, 13))
        .draw()?;
    root.present()?;
    Ok(())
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

    /// Pixels of `img` within `tolerance` of `colour` in every channel, in the rows `rows`.
    fn count(img: &RgbImage, colour: [u8; 3], tolerance: u8, rows: std::ops::Range<u32>) -> usize {
        let w = img.width as usize * 3;
        img.pixels[rows.start as usize * w..rows.end as usize * w]
            .chunks(3)
            .filter(|p| (0..3).all(|c| p[c].abs_diff(colour[c]) <= tolerance))
            .count()
    }

    #[test]
    fn a_chart_draws_each_series_in_its_colour_with_text_in_the_bundled_font() {
        let red = [220, 40, 40];
        let img = line_chart(
            "loss of the master policy",
            "epoch",
            "loss",
            &[Series {
                name: "train loss".into(),
                colour: red,
                values: vec![Some(2.0), Some(1.0), None, Some(0.5)],
            }],
        );
        assert_eq!((img.width, img.height), (W, H));
        let reds = count(&img, red, 0, 0..H);
        assert!(reds > 150, "{reds} red pixels");
        // The title above the axes, tick values and axis names: dark, anti-aliased text.
        let title = count(&img, [0, 0, 0], 90, 0..30);
        assert!(title > 150, "title: {title} dark pixels");
        let text = count(&img, [0, 0, 0], 90, 0..H);
        assert!(text > 1500, "axes, ticks and labels: {text} dark pixels");
    }
}
