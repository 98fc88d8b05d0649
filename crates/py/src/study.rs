//! Design studies: the size of a study and the rows of some of its variants, so that
//! `tailsit.study.run` can spread variants over Dask workers.
use crate::linear::to_py;
use crate::prelude::*;
use tailsit_study::{analyse_variant, variants, StudyFile};

fn parse(text: &str, base_dir: &str) -> PyResult<StudyFile> {
    StudyFile::from_toml_str(text, "study", std::path::Path::new(base_dir)).map_err(input_err)
}

/// The number of variants of a study (its TOML text; relative paths against `base_dir`).
#[pyfunction]
pub(crate) fn study_size(text: &str, base_dir: &str) -> PyResult<usize> {
    let s = parse(text, base_dir)?;
    Ok(variants(&s).map_err(input_err)?.len())
}

/// The rows (dicts) of the variants `indices` of a study, computed on `threads` threads
/// (0 = all cores) with the GIL released; in `indices` order.
#[pyfunction]
#[pyo3(signature = (text, base_dir, indices, threads = 0))]
pub(crate) fn study_rows<'py>(
    py: Python<'py>,
    text: &str,
    base_dir: &str,
    indices: Vec<usize>,
    threads: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let pool = tailsit_dynamics::parallel::pool(threads).map_err(py_err)?;
    let s = parse(text, base_dir)?;
    let vs = variants(&s).map_err(input_err)?;
    if let Some(i) = indices.iter().find(|i| **i >= vs.len()) {
        return Err(input_err(format!(
            "variant {i} out of range: the study has {} variants",
            vs.len()
        )));
    }
    let rows = py.detach(|| {
        use rayon::prelude::*;
        pool.install(|| -> Vec<tailsit_study::Row> {
            indices
                .par_iter()
                .map(|i| analyse_variant(&s, &vs[*i]))
                .collect()
        })
    });
    to_py(py, &rows)
}
