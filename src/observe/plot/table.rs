//! What the figures share: the CSV tables they read, the case captions, the
//! legend header drawn above the panels (off the data), and the PNG written
//! under a temporary name and moved into place only once it is drawn.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, InputErrors, Result};
use crate::observe::case::Case;

static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// Series colours, in order.
pub const COLORS: [RGBColor; 6] = [BLUE, RED, GREEN, BLACK, MAGENTA, CYAN];

/// The drawing area type of the figures.
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

pub fn font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| ())
            .expect("the bundled font parses");
    });
}

pub fn plot_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Other(format!("{}: cannot draw the plot: {e}", path.display()))
}

/// A CSV file of the outputs: its header and records.
pub struct Table {
    pub path: PathBuf,
    pub headers: Vec<String>,
    pub rows: Vec<csv::StringRecord>,
}

impl Table {
    pub fn read(path: PathBuf) -> Result<Table> {
        let bad = |field: &str, e: &dyn std::fmt::Display| {
            InputErrors::single(&path, field, format!("cannot read: {e}"))
        };
        let mut rdr = csv::Reader::from_path(&path).map_err(|e| bad("(file)", &e))?;
        let headers = rdr
            .headers()
            .map_err(|e| bad("(header)", &e))?
            .iter()
            .map(str::to_string)
            .collect();
        let rows = rdr
            .records()
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| bad("(row)", &e))?;
        Ok(Table {
            path,
            headers,
            rows,
        })
    }

    pub fn col(&self, name: &str) -> Option<usize> {
        self.headers.iter().position(|h| h == name)
    }

    /// The columns `names`, or an input error saying the file is not `what`.
    pub fn cols<const N: usize>(&self, names: [&str; N], what: &str) -> Result<[usize; N]> {
        let mut out = [0; N];
        for (o, n) in out.iter_mut().zip(names) {
            *o = self.col(n).ok_or_else(|| {
                InputErrors::single(&self.path, "(header)", format!("not {what}: no `{n}`"))
            })?;
        }
        Ok(out)
    }

    /// A run folder's time series: `timeseries.csv`, else `timeseries.parquet`
    /// (a run with `output.series_format = "parquet"`), its values the same.
    pub fn read_series(dir: &Path) -> Result<Table> {
        let csv = dir.join("timeseries.csv");
        let pq = dir.join("timeseries.parquet");
        if csv.exists() || !pq.exists() {
            return Table::read(csv);
        }
        let (headers, cols) = crate::observe::parquet::read_float_columns(&pq)?;
        let n = cols.first().map_or(0, Vec::len);
        let rows = (0..n)
            .map(|r| cols.iter().map(|c| c[r].to_string()).collect())
            .collect();
        Ok(Table {
            path: pq,
            headers,
            rows,
        })
    }

    /// A cell as a number (NaN when empty or not a number).
    pub fn num(rec: &csv::StringRecord, i: usize) -> f64 {
        rec[i].parse().unwrap_or(f64::NAN)
    }
}

/// The case of a study folder's runs (`results.jsonl`; none in folders from
/// before it was recorded): what they share, and "varies by run" for what an
/// axis changes (the lines are in the order the runs finished).
pub fn study_case(dir: &Path) -> Option<Case> {
    let text = std::fs::read_to_string(dir.join("results.jsonl")).ok()?;
    let cases: Vec<Case> = text
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter_map(|v| serde_json::from_value(v.get("case")?.clone()).ok())
        .collect();
    let first = cases.first()?.clone();
    let varies = "varies by run";
    let same = |f: &dyn Fn(&Case) -> String| cases.iter().all(|c| f(c) == f(&first));
    Some(Case {
        sea: if same(&|c| c.sea.clone()) {
            first.sea.clone()
        } else {
            format!("sea {varies}")
        },
        ahc_mode: if same(&|c| c.ahc_mode.clone()) {
            first.ahc_mode.clone()
        } else {
            varies.into()
        },
        duration_s: if same(&|c| c.duration_s.to_string()) {
            first.duration_s
        } else {
            f64::NAN
        },
    })
}

/// "sea …, AHC …, run length … s", or what is unknown.
pub fn case_text(case: Option<&Case>) -> String {
    match case {
        Some(c) if c.duration_s.is_nan() => {
            format!("{}; AHC {}; run length varies by run", c.sea, c.ahc_mode)
        }
        Some(c) => format!(
            "{}; AHC {}; run length {} s",
            c.sea, c.ahc_mode, c.duration_s
        ),
        None => "sea state, AHC mode and run length not recorded in this folder".into(),
    }
}

/// Height (px) of a header with `entries` legend lines.
pub fn header_height(entries: usize) -> u32 {
    70 + 22 * entries as u32
}

/// The title, a subtitle (the case) and one legend line per entry (a line of its
/// colour, then its text), drawn in `area` above the panels so no legend covers
/// the data.
pub fn header(
    area: &Area,
    out: &Path,
    (title, subtitle): (&str, &str),
    entries: &[(String, RGBColor)],
) -> Result<()> {
    let e = |e| plot_err(out, e);
    area.draw(&Text::new(title, (20, 10), ("sans-serif", 22)))
        .map_err(e)?;
    area.draw(&Text::new(subtitle, (20, 40), ("sans-serif", 15)))
        .map_err(e)?;
    for (i, (text, c)) in entries.iter().enumerate() {
        let y = 68 + 22 * i as i32;
        area.draw(&PathElement::new(
            vec![(24, y + 8), (54, y + 8)],
            c.stroke_width(3),
        ))
        .map_err(e)?;
        area.draw(&Text::new(text.as_str(), (64, y), ("sans-serif", 15)))
            .map_err(e)?;
    }
    Ok(())
}

/// The PNG tEXt keyword and value prefix that mark a plot of this program.
const SOFTWARE: (&str, &str) = ("Software", "ahcsim");

/// Whether the file at `path` is a PNG this program wrote (its `Software`
/// text says ahcsim): such a file may be drawn over, any other is left alone.
pub fn is_our_plot(path: &Path) -> bool {
    let Ok(file) = std::fs::File::open(path) else {
        return false;
    };
    let Ok(reader) = png::Decoder::new(std::io::BufReader::new(file)).read_info() else {
        return false;
    };
    reader
        .info()
        .uncompressed_latin1_text
        .iter()
        .any(|t| t.keyword == SOFTWARE.0 && t.text.split(' ').next() == Some(SOFTWARE.1))
}

/// Draws a figure of `size` px into `out` with `draw`: into memory, encoded
/// with a `Software` text naming this program, and written whole
/// ([`crate::observe::write_atomic`]), so a failure leaves no file (and no
/// half-drawn one) behind.
pub fn write_png(
    out: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> Result<()>,
) -> Result<()> {
    let mut pixels = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_err(out, e))?;
        draw(&root)?;
        root.present().map_err(|e| plot_err(out, e))?;
    }
    let mut bytes = Vec::new();
    (|| {
        let mut enc = png::Encoder::new(&mut bytes, size.0, size.1);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.add_text_chunk(
            SOFTWARE.0.into(),
            format!("{} {}", SOFTWARE.1, env!("CARGO_PKG_VERSION")),
        )?;
        enc.write_header()?.write_image_data(&pixels)
    })()
    .map_err(|e| plot_err(out, e))?;
    crate::observe::write_atomic(out, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A study's caption names what its runs share, whatever order they
    /// finished in, and what an axis varies as varying.
    #[test]
    fn study_case_is_what_the_runs_share() {
        let dir = tempfile::tempdir().unwrap();
        let line = |run: usize, sea: &str| {
            format!(
                "{{\"run\":{run},\"case\":{{\"sea\":\"{sea}\",\"ahc_mode\":\"off\",\"duration_s\":600.0}}}}\n"
            )
        };
        let write =
            |lines: String| std::fs::write(dir.path().join("results.jsonl"), lines).unwrap();
        write(line(1, "record level4.csv") + &line(0, "record level3.csv"));
        let c = study_case(dir.path()).unwrap();
        assert_eq!(
            (c.sea.as_str(), c.ahc_mode.as_str(), c.duration_s),
            ("sea varies by run", "off", 600.0)
        );
        write(line(1, "calm") + &line(0, "calm"));
        assert_eq!(study_case(dir.path()).unwrap().sea, "calm");
    }
}
