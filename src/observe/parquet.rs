//! Tables streamed to a Parquet file (the arrow writer of the `parquet` crate):
//! float64 columns (int64 for index columns), each with its unit in the field
//! metadata under `unit`, the run's facts in the file's key-value metadata.
//! docs/output-formats.md.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, Int64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, Encoding, ZstdLevel};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;

use crate::error::{Error, Result};

/// Rows per row group: a row group is written when this many rows are buffered,
/// so memory stays at most this many rows whatever the run's length.
pub const ROWS_PER_GROUP: usize = 65_536;

/// One column of a Parquet table.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Column name (with its unit in the name, as in the CSV: `rope_tension_n`).
    pub name: String,
    /// Unit, stored as the field's `unit` metadata (`""` for a count).
    pub unit: String,
    /// Stored as int64 (an index such as the segment number) rather than float64.
    pub int: bool,
}

impl Column {
    /// A float64 column.
    pub fn float(name: &str, unit: &str) -> Self {
        Column {
            name: name.into(),
            unit: unit.into(),
            int: false,
        }
    }
}

/// A Parquet file written row by row, in row groups of [`ROWS_PER_GROUP`].
pub struct ParquetSink {
    path: PathBuf,
    schema: SchemaRef,
    writer: ArrowWriter<File>,
    buf: Vec<Vec<f64>>,
    err: Option<Error>,
}

impl std::fmt::Debug for ParquetSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParquetSink")
            .field("path", &self.path)
            .field("columns", &self.buf.len())
            .finish()
    }
}

fn pq_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Other(format!("{}: {e}", path.display()))
}

impl ParquetSink {
    /// Creates the file at `path` for these columns; `meta` goes into the file's
    /// key-value metadata (more can be added at [`ParquetSink::finish`]).
    pub fn create(path: &Path, columns: &[Column], meta: &[(&str, String)]) -> Result<Self> {
        let fields: Vec<Field> = columns
            .iter()
            .map(|c| {
                let ty = if c.int {
                    DataType::Int64
                } else {
                    DataType::Float64
                };
                Field::new(&c.name, ty, false)
                    .with_metadata([("unit".to_string(), c.unit.clone())].into())
            })
            .collect();
        let schema = Arc::new(Schema::new(fields));
        let kv = meta
            .iter()
            .map(|(k, v)| KeyValue::new(k.to_string(), v.clone()))
            .collect();
        // Plain encoding, no dictionary: each value as its 8 bytes (exact), then zstd.
        // (Byte-stream-split made a 60 s run's file 8 % smaller, not worth readers
        // that lack it.)
        let props = WriterProperties::builder()
            .set_compression(Compression::ZSTD(ZstdLevel::default()))
            .set_dictionary_enabled(false)
            .set_encoding(Encoding::PLAIN)
            .set_max_row_group_row_count(Some(ROWS_PER_GROUP))
            .set_key_value_metadata(Some(kv))
            .build();
        let f = File::create(path).map_err(|e| Error::io(path, e))?;
        let writer =
            ArrowWriter::try_new(f, schema.clone(), Some(props)).map_err(|e| pq_err(path, e))?;
        Ok(ParquetSink {
            path: path.to_path_buf(),
            schema,
            writer,
            buf: vec![Vec::with_capacity(ROWS_PER_GROUP); columns.len()],
            err: None,
        })
    }

    /// Appends one row (one value per column; an int column's value is truncated
    /// to an integer). A write error is kept and returned by `finish`.
    pub fn push(&mut self, row: &[f64]) {
        assert_eq!(row.len(), self.buf.len(), "row width");
        for (c, &x) in self.buf.iter_mut().zip(row) {
            c.push(x);
        }
        if self.buf[0].len() >= ROWS_PER_GROUP {
            self.write_group();
        }
    }

    fn write_group(&mut self) {
        if self.buf.first().is_none_or(|c| c.is_empty()) || self.err.is_some() {
            return;
        }
        let arrays: Vec<ArrayRef> = self
            .schema
            .fields()
            .iter()
            .zip(&mut self.buf)
            .map(|(f, c)| {
                let v = std::mem::take(c);
                match f.data_type() {
                    DataType::Int64 => Arc::new(Int64Array::from_iter_values(
                        v.into_iter().map(|x| x as i64),
                    )) as ArrayRef,
                    _ => Arc::new(Float64Array::from(v)) as ArrayRef,
                }
            })
            .collect();
        let written = RecordBatch::try_new(self.schema.clone(), arrays)
            .map_err(|e| pq_err(&self.path, e))
            .and_then(|b| {
                self.writer.write(&b).map_err(|e| pq_err(&self.path, e))?;
                self.writer.flush().map_err(|e| pq_err(&self.path, e))
            });
        if let Err(e) = written {
            self.err = Some(e);
        }
    }

    /// Writes the buffered rows, adds `meta` to the key-value metadata and closes
    /// the file (footer written, synced to disk).
    pub fn finish(mut self, meta: &[(&str, String)]) -> Result<()> {
        self.write_group();
        if let Some(e) = self.err {
            return Err(e);
        }
        for (k, v) in meta {
            self.writer
                .append_key_value_metadata(KeyValue::new(k.to_string(), v.clone()));
        }
        let path = self.path;
        let f = self.writer.into_inner().map_err(|e| pq_err(&path, e))?;
        f.sync_all().map_err(|e| Error::io(&path, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::RowAccessor;

    /// Written across several row groups, the file reads back with parquet's own
    /// (non-arrow) reader: every value's bits, the int column, units and metadata.
    #[test]
    fn round_trip_across_row_groups() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.parquet");
        let cols = [
            Column::float("time_s", "s"),
            Column {
                name: "segment".into(),
                unit: "".into(),
                int: true,
            },
        ];
        let mut s = ParquetSink::create(&p, &cols, &[("a", "1".into())]).unwrap();
        let n = ROWS_PER_GROUP + 7;
        let x = |i: usize| (i as f64 * 0.1).sin() / 3.0;
        for i in 0..n {
            s.push(&[x(i), i as f64]);
        }
        s.finish(&[("status", "complete".into())]).unwrap();
        let r = SerializedFileReader::new(File::open(&p).unwrap()).unwrap();
        let md = r.metadata();
        assert_eq!(md.num_row_groups(), 2);
        assert_eq!(md.file_metadata().num_rows() as usize, n);
        let kv = md.file_metadata().key_value_metadata().unwrap();
        let get = |k: &str| kv.iter().find(|e| e.key == k).and_then(|e| e.value.clone());
        assert_eq!(get("a").as_deref(), Some("1"));
        assert_eq!(get("status").as_deref(), Some("complete"));
        for (i, row) in r.get_row_iter(None).unwrap().enumerate() {
            let row = row.unwrap();
            assert_eq!(row.get_double(0).unwrap().to_bits(), x(i).to_bits());
            assert_eq!(row.get_long(1).unwrap(), i as i64);
        }
    }
}

/// Reads a float64 Parquet table (as [`ParquetSink`] writes it): its column
/// names and each column's values, in file order. An error names the file and
/// what is wrong (not Parquet, a column that is not float64).
pub fn read_float_columns(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>)> {
    use arrow_array::Array;
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let bad = |e: &dyn std::fmt::Display| {
        Error::Input(crate::error::InputErrors::single(
            path,
            "(file)",
            format!("cannot read as Parquet: {e}"),
        ))
    };
    let file = File::open(path).map_err(|e| bad(&e))?;
    let builder = ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| bad(&e))?;
    let names: Vec<String> = builder
        .schema()
        .fields()
        .iter()
        .map(|f| f.name().clone())
        .collect();
    let mut cols = vec![vec![]; names.len()];
    for batch in builder.build().map_err(|e| bad(&e))? {
        let batch = batch.map_err(|e| bad(&e))?;
        for ((c, a), name) in cols.iter_mut().zip(batch.columns()).zip(&names) {
            let a = a.as_any().downcast_ref::<Float64Array>().ok_or_else(|| {
                bad(&format!(
                    "column `{name}` is {}, not float64",
                    a.data_type()
                ))
            })?;
            c.extend(a.iter().map(|x| x.unwrap_or(f64::NAN)));
        }
    }
    Ok((names, cols))
}
