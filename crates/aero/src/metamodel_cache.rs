//! A cache of trained propeller metamodels on disk, so that loading a vehicle costs
//! milliseconds instead of the ~0.4 s of training.
//!
//! **Key.** SHA-256 of everything the trained network depends on: the propeller's
//! [`Propeller::fingerprint`] (diameter, blades, stations, the section interpolant),
//! every field of [`MetamodelSettings`], and the source text of the training code
//! itself (`rbf.rs`, `metamodel.rs`, `propeller.rs`, compiled in), so that a change
//! of the training algorithm or the BEMT can never serve a stale network.
//!
//! **File.** `<dir>/metamodel-<first 32 hex digits of the key>.bin`: an 8-byte magic
//! and format version, the full 32-byte key, the centre count, the polynomial tail's
//! degree, the parameters (centres, weights, the tail's coefficients, bias, Gaussian
//! exponent, output scales) as little-endian `f64` (bit-exact: a cached model evaluates identically to a freshly
//! trained one), and a SHA-256 checksum of all of the above. A file that is short,
//! has another magic, another key (stale) or a wrong checksum (corrupt) is ignored
//! and replaced. Files are written to a temporary file in the same folder and
//! renamed, so a reader never sees half a file.
//!
//! **Where.** [`MetamodelCache::from_env`]: `$TAILSIT_CACHE_DIR` when set (`off` or
//! empty disables the cache), else the platform's cache folder (`$XDG_CACHE_HOME` or
//! `~/.cache` on Linux, `~/Library/Caches` on macOS, `%LOCALAPPDATA%` on Windows)
//! followed by `tailsit`. A cache that cannot be written (read-only home) is not an
//! error: the model is trained and used as before.
use crate::metamodel::{MetamodelSettings, PropellerMetamodel};
use crate::propeller::Propeller;
use crate::rbf::{monomials, RbfNetwork};
use crate::AeroError;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"TSITMM02";
const TRAINING_SOURCES: [&str; 3] = [
    include_str!("rbf.rs"),
    include_str!("metamodel.rs"),
    include_str!("propeller.rs"),
];

/// Where trained metamodels are kept (or nowhere).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MetamodelCache {
    dir: Option<PathBuf>,
}

/// What [`MetamodelCache::train`] did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CacheOutcome {
    /// The model was read from the cache.
    Hit,
    /// No cached model: trained and stored.
    Trained,
    /// A cached file was unusable (the reason): trained and stored anew.
    Rebuilt(String),
    /// The cache is disabled: trained, not stored.
    Disabled,
    /// Trained; the cache could not be written (the reason).
    NotStored(String),
}

impl MetamodelCache {
    /// No cache: every load trains.
    pub fn disabled() -> Self {
        MetamodelCache { dir: None }
    }
    /// A cache in this folder (created when first written).
    pub fn at(dir: impl Into<PathBuf>) -> Self {
        MetamodelCache {
            dir: Some(dir.into()),
        }
    }
    /// The default cache: `$TAILSIT_CACHE_DIR` (`off` or empty: disabled), else the
    /// platform's cache folder plus `tailsit`.
    pub fn from_env() -> Self {
        match std::env::var_os("TAILSIT_CACHE_DIR") {
            Some(v) if v.is_empty() || v == "off" => Self::disabled(),
            Some(v) => Self::at(PathBuf::from(v)),
            None => match dirs::cache_dir() {
                Some(d) => Self::at(d.join("tailsit")),
                None => Self::disabled(),
            },
        }
    }
    /// The folder, when enabled.
    pub fn dir(&self) -> Option<&Path> {
        self.dir.as_deref()
    }

    /// The cache key of a propeller and training settings.
    pub fn key(prop: &Propeller, s: &MetamodelSettings) -> [u8; 32] {
        let mut h = Sha256::new();
        for src in TRAINING_SOURCES {
            h.update((src.len() as u64).to_le_bytes());
            h.update(src.as_bytes());
        }
        h.update(prop.fingerprint());
        for v in s.omega_rad_s.iter().chain(&s.u_p_m_s).chain(&[
            s.w_p_max_m_s,
            s.spread,
            s.rho_kg_m3,
            s.rcond,
            s.slab_w_p_max_m_s,
            s.inflow_ratio_max.unwrap_or(f64::INFINITY),
        ]) {
            h.update(v.to_le_bytes());
        }
        h.update((s.samples as u64).to_le_bytes());
        h.update(s.seed.to_le_bytes());
        h.update((s.max_centres as u64).to_le_bytes());
        h.update((s.tail_degree as u64).to_le_bytes());
        h.update((s.slab_samples as u64).to_le_bytes());
        h.finalize().into()
    }

    /// The file a key is stored in.
    pub fn file_for(&self, key: &[u8; 32]) -> Option<PathBuf> {
        let hex: String = key[..16].iter().map(|b| format!("{b:02x}")).collect();
        self.dir
            .as_ref()
            .map(|d| d.join(format!("metamodel-{hex}.bin")))
    }

    /// The trained metamodel of `prop` with settings `s`: from the cache when a valid
    /// entry exists, else trained (and stored).
    pub fn train(
        &self,
        prop: &Propeller,
        s: &MetamodelSettings,
    ) -> Result<(PropellerMetamodel, CacheOutcome), AeroError> {
        let key = Self::key(prop, s);
        let Some(file) = self.file_for(&key) else {
            return Ok((PropellerMetamodel::train(prop, s)?, CacheOutcome::Disabled));
        };
        let stale = match std::fs::read(&file) {
            Ok(bytes) => match decode(&bytes, &key, s, prop) {
                Ok(m) => return Ok((m, CacheOutcome::Hit)),
                Err(why) => Some(why),
            },
            Err(_) => None,
        };
        let m = PropellerMetamodel::train(prop, s)?;
        let outcome = match store(&file, &encode(&m, &key)) {
            Err(e) => CacheOutcome::NotStored(e.to_string()),
            Ok(()) => match stale {
                Some(why) => CacheOutcome::Rebuilt(why),
                None => CacheOutcome::Trained,
            },
        };
        Ok((m, outcome))
    }
}

fn encode(m: &PropellerMetamodel, key: &[u8; 32]) -> Vec<u8> {
    let (centres, weights, bias, b2) = m.net.parts();
    let (degree, poly) = m.net.tail();
    let mut out = Vec::with_capacity(72 + 8 * (7 * centres.len() + 4 * poly.len() + 9) + 32);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(key);
    out.extend_from_slice(&(centres.len() as u64).to_le_bytes());
    out.extend_from_slice(&(degree as u64).to_le_bytes());
    let mut put = |v: f64| out.extend_from_slice(&v.to_le_bytes());
    centres.iter().flatten().for_each(|v| put(*v));
    weights.iter().flatten().for_each(|v| put(*v));
    poly.iter().flatten().for_each(|v| put(*v));
    bias.iter().for_each(|v| put(*v));
    put(b2);
    m.scale.iter().for_each(|v| put(*v));
    let sum: [u8; 32] = Sha256::digest(&out).into();
    out.extend_from_slice(&sum);
    out
}

fn decode(
    bytes: &[u8],
    key: &[u8; 32],
    s: &MetamodelSettings,
    prop: &Propeller,
) -> Result<PropellerMetamodel, String> {
    let head = MAGIC.len() + 32 + 16;
    if bytes.len() < head + 32 || &bytes[..8] != MAGIC {
        return Err("not a tailsit metamodel file (or an older format)".into());
    }
    let (body, sum) = bytes.split_at(bytes.len() - 32);
    if Sha256::digest(body).as_slice() != sum {
        return Err("checksum mismatch (corrupt file)".into());
    }
    if &body[8..40] != key {
        return Err("stale: trained for another propeller or settings".into());
    }
    let m = u64::from_le_bytes(body[40..48].try_into().map_err(|_| "short header")?) as usize;
    let degree = u64::from_le_bytes(body[48..56].try_into().map_err(|_| "short header")?);
    if degree > 2 {
        return Err(format!("polynomial tail of degree {degree} (at most 2)"));
    }
    let degree = degree as usize;
    let nt = monomials(3, degree).len();
    let n_f64 = 7 * m + 4 * nt + 4 + 1 + 4;
    if m > 100_000 || body.len() != head + 8 * n_f64 {
        return Err(format!("length {} does not fit {m} centres", bytes.len()));
    }
    let vals: Vec<f64> = body[head..]
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
        .collect();
    let centres = (0..m).map(|i| [vals[3 * i], vals[3 * i + 1], vals[3 * i + 2]]);
    let w0 = 3 * m;
    let weights = (0..m).map(|i| std::array::from_fn(|k| vals[w0 + 4 * i + k]));
    let p0 = 7 * m;
    let poly = (0..nt)
        .map(|i| std::array::from_fn(|k| vals[p0 + 4 * i + k]))
        .collect();
    let b0 = 7 * m + 4 * nt;
    let bias = std::array::from_fn(|k| vals[b0 + k]);
    let b2 = vals[b0 + 4];
    let scale: [f64; 4] = std::array::from_fn(|k| vals[b0 + 5 + k]);
    let net = RbfNetwork::from_parts(
        centres.collect(),
        weights.collect(),
        bias,
        b2,
        (degree, poly),
    )
    .ok_or("parameters out of range")?;
    if !scale.iter().all(|v| v.is_finite() && *v > 0.0) {
        return Err("output scales out of range".into());
    }
    Ok(PropellerMetamodel {
        net,
        settings: *s,
        scale,
        table: None,
        cut_m: crate::metamodel::cut_m(prop, s).map_err(|e| e.to_string())?,
    })
}

fn store(file: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let dir = file.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.subsec_nanos())
        .unwrap_or(0);
    let tmp = dir.join(format!(
        ".{}.tmp-{}-{nanos}",
        file.file_name().and_then(|n| n.to_str()).unwrap_or("cache"),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, file)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
