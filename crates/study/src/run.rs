//! Running a study: in parallel, resumable through a journal, results to CSV or Parquet.
//!
//! Every finished variant's row is appended (one JSON line, flushed) to the journal
//! `<out>.journal.jsonl`. A run first reads the journal and skips every variant whose
//! key it already holds, so a study stopped by Ctrl-C or killed restarts where it
//! stopped and never recomputes a finished variant (a torn last line is ignored).
//! The result file is written atomically from the rows, in variant order.
use crate::analyse::{analyse_variant_with_cancel, Row};
use crate::file::StudyFile;
use crate::variant::variants;
use crate::StudyError;
use rayon::prelude::*;
use std::collections::{BTreeSet, HashMap};
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// How a study runs.
#[derive(Clone, Copy)]
pub struct RunOptions<'a> {
    /// The journal of finished rows (None: no journal, nothing resumable).
    pub journal: Option<&'a Path>,
    /// Called with (finished, total) after every variant (from worker threads).
    pub progress: &'a (dyn Fn(usize, usize) + Sync),
    /// Stops before the next variant when set.
    pub cancel: Option<&'a AtomicBool>,
}

impl std::fmt::Debug for RunOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "RunOptions(journal {:?})", self.journal)
    }
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyOutcome {
    /// Every variant's row, in variant order.
    pub rows: Vec<Row>,
    /// Rows computed by this run.
    pub computed: usize,
    /// Rows taken from the journal.
    pub reused: usize,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> StudyError + '_ {
    move |cause| StudyError::Io {
        path: path.display().to_string(),
        cause,
    }
}

/// The journal's rows by key (lines that do not parse, a torn last line among them,
/// are skipped).
pub fn read_journal(path: &Path) -> Result<HashMap<String, Row>, StudyError> {
    let mut out = HashMap::new();
    let f = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(out),
        Err(e) => return Err(io(path)(e)),
    };
    for line in std::io::BufReader::new(f).lines() {
        let line = line.map_err(io(path))?;
        if let Ok(r) = serde_json::from_str::<Row>(&line) {
            out.insert(r.key.clone(), r);
        }
    }
    Ok(out)
}

/// Runs every variant of a study not yet in the journal.
pub fn run_study(study: &StudyFile, o: RunOptions<'_>) -> Result<StudyOutcome, StudyError> {
    let vs = variants(study).map_err(StudyError::Base)?;
    let total = vs.len();
    let known = match o.journal {
        Some(j) => read_journal(j)?,
        None => HashMap::new(),
    };
    let pending: Vec<usize> = (0..total)
        .filter(|i| !known.contains_key(&vs[*i].key))
        .collect();
    let reused = total - pending.len();
    let journal = match o.journal {
        Some(j) => {
            if let Some(d) = j.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(d).map_err(io(d))?;
            }
            let mut f = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(j)
                .map_err(io(j))?;
            // a torn last line (a killed run) is ended, so the next row starts afresh
            let torn = std::fs::read(j)
                .map_err(io(j))?
                .last()
                .is_some_and(|b| *b != b'\n');
            if torn {
                writeln!(f).map_err(io(j))?;
            }
            Some(Mutex::new(f))
        }
        None => None,
    };
    let done = AtomicUsize::new(reused);
    (o.progress)(reused, total);
    let fresh: Vec<Option<Result<Row, StudyError>>> = pending
        .par_iter()
        .map(|&i| {
            if o.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return None;
            }
            let row = analyse_variant_with_cancel(study, &vs[i], o.cancel)?;
            if let (Some(j), Some(path)) = (&journal, o.journal) {
                let line = match serde_json::to_string(&row) {
                    Ok(l) => l,
                    Err(e) => return Some(Err(StudyError::Parquet(e.to_string()))),
                };
                let mut f = j.lock().unwrap_or_else(|p| p.into_inner());
                if let Err(e) = writeln!(f, "{line}").and_then(|_| f.flush()) {
                    return Some(Err(io(path)(e)));
                }
            }
            (o.progress)(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            Some(Ok(row))
        })
        .collect();
    let computed = fresh.iter().filter(|r| r.is_some()).count();
    let mut by_index: HashMap<usize, Row> = HashMap::new();
    for r in fresh.into_iter().flatten() {
        let r = r?;
        by_index.insert(r.index, r);
    }
    if by_index.len() + reused < total {
        return Err(StudyError::Cancelled {
            done: by_index.len() + reused,
            total,
        });
    }
    let rows = vs
        .iter()
        .map(|v| {
            by_index.remove(&v.index).unwrap_or_else(|| {
                let mut r = known[&v.key].clone();
                r.index = v.index;
                r
            })
        })
        .collect();
    Ok(StudyOutcome {
        rows,
        computed,
        reused,
    })
}

/// The result table's columns: index, key, status, message, the parameters, every
/// metric and verdict any row has (sorted), seconds.
pub fn columns(rows: &[Row]) -> (Vec<String>, Vec<String>, Vec<String>) {
    let mut params: Vec<String> = Vec::new();
    for r in rows {
        for k in r.parameters.keys() {
            if !params.contains(k) {
                params.push(k.clone());
            }
        }
    }
    let metrics: BTreeSet<String> = rows
        .iter()
        .flat_map(|r| r.metrics.keys().cloned())
        .collect();
    let verdicts: BTreeSet<String> = rows
        .iter()
        .flat_map(|r| r.verdicts.keys().cloned())
        .collect();
    (
        params,
        metrics.into_iter().collect(),
        verdicts.into_iter().collect(),
    )
}

fn write_csv(path: &Path, rows: &[Row]) -> Result<(), StudyError> {
    let (p, m, v) = columns(rows);
    let tmp = tmp_path(path);
    let mut f = std::io::BufWriter::new(std::fs::File::create(&tmp).map_err(io(&tmp))?);
    let q = |s: &str| {
        if s.contains([',', '"', '\n']) {
            format!("\"{}\"", s.replace('"', "\"\""))
        } else {
            s.to_string()
        }
    };
    let mut head = vec![
        "index".to_string(),
        "key".into(),
        "status".into(),
        "message".into(),
    ];
    head.extend(p.iter().cloned());
    head.extend(m.iter().cloned());
    head.extend(v.iter().cloned());
    head.push("seconds".into());
    writeln!(
        f,
        "{}",
        head.iter().map(|h| q(h)).collect::<Vec<_>>().join(",")
    )
    .map_err(io(&tmp))?;
    for r in rows {
        let num = |x: Option<&f64>| {
            x.filter(|x| x.is_finite())
                .map_or(String::new(), |x| format!("{x}"))
        };
        let mut cells = vec![
            r.index.to_string(),
            r.key.clone(),
            r.status.clone(),
            q(&r.message),
        ];
        cells.extend(p.iter().map(|k| num(r.parameters.get(k))));
        cells.extend(m.iter().map(|k| num(r.metrics.get(k))));
        cells.extend(
            v.iter()
                .map(|k| q(r.verdicts.get(k).map_or("", |s| s.as_str()))),
        );
        cells.push(format!("{}", r.seconds));
        writeln!(f, "{}", cells.join(",")).map_err(io(&tmp))?;
    }
    f.flush().map_err(io(&tmp))?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(io(path))
}

fn tmp_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(format!(".tmp{}", std::process::id()));
    path.with_file_name(name)
}

fn write_parquet(path: &Path, rows: &[Row]) -> Result<(), StudyError> {
    use parquet::basic::{LogicalType, Repetition, Type as Phys};
    use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
    use parquet::file::properties::WriterProperties;
    use parquet::file::writer::SerializedFileWriter;
    use parquet::schema::types::Type;
    use std::sync::Arc;
    let pq = |e: parquet::errors::ParquetError| StudyError::Parquet(e.to_string());
    let (p, m, v) = columns(rows);
    let num = |name: &str| {
        Type::primitive_type_builder(name, Phys::DOUBLE)
            .with_repetition(Repetition::REQUIRED)
            .build()
            .map(Arc::new)
    };
    let text = |name: &str| {
        Type::primitive_type_builder(name, Phys::BYTE_ARRAY)
            .with_repetition(Repetition::REQUIRED)
            .with_logical_type(Some(LogicalType::String))
            .build()
            .map(Arc::new)
    };
    let mut fields = vec![
        Type::primitive_type_builder("index", Phys::INT64)
            .with_repetition(Repetition::REQUIRED)
            .build()
            .map(Arc::new)
            .map_err(pq)?,
        text("key").map_err(pq)?,
        text("status").map_err(pq)?,
        text("message").map_err(pq)?,
    ];
    for k in p.iter().chain(&m) {
        fields.push(num(k).map_err(pq)?);
    }
    for k in &v {
        fields.push(text(k).map_err(pq)?);
    }
    fields.push(num("seconds").map_err(pq)?);
    let schema = Arc::new(
        Type::group_type_builder("study")
            .with_fields(fields)
            .build()
            .map_err(pq)?,
    );
    let tmp = tmp_path(path);
    let file = std::fs::File::create(&tmp).map_err(io(&tmp))?;
    let mut w =
        SerializedFileWriter::new(file, schema, Arc::new(WriterProperties::builder().build()))
            .map_err(pq)?;
    let mut g = w.next_row_group().map_err(pq)?;
    let write_f64 = |g: &mut parquet::file::writer::SerializedRowGroupWriter<'_, std::fs::File>,
                     vals: Vec<f64>|
     -> Result<(), StudyError> {
        let mut c = g
            .next_column()
            .map_err(pq)?
            .ok_or_else(|| StudyError::Parquet("column missing".into()))?;
        c.typed::<DoubleType>()
            .write_batch(&vals, None, None)
            .map_err(pq)?;
        c.close().map_err(pq)
    };
    let write_text =
        |g: &mut parquet::file::writer::SerializedRowGroupWriter<'_, std::fs::File>,
         vals: Vec<String>|
         -> Result<(), StudyError> {
            let mut c = g
                .next_column()
                .map_err(pq)?
                .ok_or_else(|| StudyError::Parquet("column missing".into()))?;
            let b: Vec<ByteArray> = vals.iter().map(|s| ByteArray::from(s.as_str())).collect();
            c.typed::<ByteArrayType>()
                .write_batch(&b, None, None)
                .map_err(pq)?;
            c.close().map_err(pq)
        };
    {
        let mut c = g
            .next_column()
            .map_err(pq)?
            .ok_or_else(|| StudyError::Parquet("column missing".into()))?;
        let idx: Vec<i64> = rows.iter().map(|r| r.index as i64).collect();
        c.typed::<Int64Type>()
            .write_batch(&idx, None, None)
            .map_err(pq)?;
        c.close().map_err(pq)?;
    }
    write_text(&mut g, rows.iter().map(|r| r.key.clone()).collect())?;
    write_text(&mut g, rows.iter().map(|r| r.status.clone()).collect())?;
    write_text(&mut g, rows.iter().map(|r| r.message.clone()).collect())?;
    for k in &p {
        write_f64(
            &mut g,
            rows.iter()
                .map(|r| r.parameters.get(k).copied().unwrap_or(f64::NAN))
                .collect(),
        )?;
    }
    for k in &m {
        write_f64(
            &mut g,
            rows.iter()
                .map(|r| r.metrics.get(k).copied().unwrap_or(f64::NAN))
                .collect(),
        )?;
    }
    for k in &v {
        write_text(
            &mut g,
            rows.iter()
                .map(|r| r.verdicts.get(k).cloned().unwrap_or_default())
                .collect(),
        )?;
    }
    write_f64(&mut g, rows.iter().map(|r| r.seconds).collect())?;
    g.close().map_err(pq)?;
    w.close().map_err(pq)?;
    std::fs::rename(&tmp, path).map_err(io(path))
}

/// Writes the rows as Parquet (`.parquet`) or CSV (anything else), atomically.
pub fn write_rows(path: &Path, rows: &[Row]) -> Result<(), StudyError> {
    let r = if path.extension().is_some_and(|e| e == "parquet") {
        write_parquet(path, rows)
    } else {
        write_csv(path, rows)
    };
    if r.is_err() {
        let _ = std::fs::remove_file(tmp_path(path));
    }
    r
}

/// The journal beside a result file: `<out>.journal.jsonl`.
pub fn journal_path(out: &Path) -> PathBuf {
    let mut name = out
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".journal.jsonl");
    out.with_file_name(name)
}
