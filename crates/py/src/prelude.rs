//! Imports every binding module shares.
pub(crate) use crate::conv::{diag_dict, finite, mat2, parse_hld, rows, set_col, vec1};
pub(crate) use crate::errors::{input_err, py_err};
pub(crate) use crate::interrupt::interruptible;
pub(crate) use crate::vehicle::Vehicle;
pub(crate) use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayLike1, PyArrayLike2,
    PyUntypedArrayMethods,
};
pub(crate) use pyo3::prelude::*;
pub(crate) use pyo3::types::PyDict;
pub(crate) use std::path::PathBuf;
pub(crate) use std::sync::Arc;
pub(crate) use tailsit_aero::{HldConfig, SectionData};
pub(crate) use tailsit_dynamics::spec::PropellerModelKind;
pub(crate) use tailsit_dynamics::{Control, Dynamics, State};
