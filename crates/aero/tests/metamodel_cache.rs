//! The metamodel cache serves bit-identical models, and detects and rebuilds corrupt,
//! truncated and stale files.
use tailsit_aero::{bundle, CacheOutcome, MetamodelCache, MetamodelSettings, Propeller};

fn prop() -> Propeller {
    Propeller::from_file(bundle::path("propellers/ts11x7.csv")).unwrap()
}

fn small() -> MetamodelSettings {
    MetamodelSettings {
        samples: 150,
        max_centres: 30,
        ..Default::default()
    }
}

/// Points over the training box and a little outside.
fn probe() -> Vec<(f64, f64, f64)> {
    let mut v = Vec::new();
    for i in 0..7 {
        for j in 0..5 {
            for k in 0..4 {
                v.push((
                    200.0 + 130.0 * i as f64,
                    -6.0 + 7.5 * j as f64,
                    -23.0 + 15.0 * k as f64,
                ));
            }
        }
    }
    v
}

fn same(a: &tailsit_aero::PropellerMetamodel, b: &tailsit_aero::PropellerMetamodel) {
    for (om, u, w) in probe() {
        let (x, y) = (a.eval(om, u, w), b.eval(om, u, w));
        assert_eq!(x.thrust_n.to_bits(), y.thrust_n.to_bits());
        assert_eq!(x.torque_nm.to_bits(), y.torque_nm.to_bits());
        assert_eq!(
            x.induced_velocity_m_s.to_bits(),
            y.induced_velocity_m_s.to_bits()
        );
        assert_eq!(x.inplane_force_n.to_bits(), y.inplane_force_n.to_bits());
    }
}

#[test]
fn miss_then_hit_gives_the_same_model_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let cache = MetamodelCache::at(dir.path());
    let p = prop();
    let fresh = tailsit_aero::PropellerMetamodel::train(&p, &small()).unwrap();
    let (m1, o1) = cache.train(&p, &small()).unwrap();
    assert_eq!(o1, CacheOutcome::Trained);
    let file = cache.file_for(&MetamodelCache::key(&p, &small())).unwrap();
    assert!(file.is_file());
    let (m2, o2) = cache.train(&p, &small()).unwrap();
    assert_eq!(o2, CacheOutcome::Hit);
    same(&fresh, &m1);
    same(&fresh, &m2);
    assert_eq!(m2.n_centres(), fresh.n_centres());
    // no temporary files left behind
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1);
}

#[test]
fn corrupt_and_truncated_files_are_detected_and_rebuilt() {
    let dir = tempfile::tempdir().unwrap();
    let cache = MetamodelCache::at(dir.path());
    let p = prop();
    let (good, _) = cache.train(&p, &small()).unwrap();
    let file = cache.file_for(&MetamodelCache::key(&p, &small())).unwrap();
    let bytes = std::fs::read(&file).unwrap();

    let mut flipped = bytes.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 0x10;
    std::fs::write(&file, &flipped).unwrap();
    let (m, o) = cache.train(&p, &small()).unwrap();
    assert!(
        matches!(&o, CacheOutcome::Rebuilt(why) if why.contains("checksum")),
        "{o:?}"
    );
    same(&good, &m);
    assert_eq!(std::fs::read(&file).unwrap(), bytes, "file repaired");

    std::fs::write(&file, &bytes[..bytes.len() / 3]).unwrap();
    let (m, o) = cache.train(&p, &small()).unwrap();
    assert!(matches!(o, CacheOutcome::Rebuilt(_)), "{o:?}");
    same(&good, &m);

    std::fs::write(&file, b"garbage").unwrap();
    let (_, o) = cache.train(&p, &small()).unwrap();
    assert!(matches!(o, CacheOutcome::Rebuilt(_)), "{o:?}");
    assert_eq!(cache.train(&p, &small()).unwrap().1, CacheOutcome::Hit);
}

#[test]
fn a_stale_entry_is_not_served() {
    let dir = tempfile::tempdir().unwrap();
    let cache = MetamodelCache::at(dir.path());
    let p = prop();
    let other = MetamodelSettings { seed: 7, ..small() };
    let ka = MetamodelCache::key(&p, &small());
    let kb = MetamodelCache::key(&p, &other);
    assert_ne!(ka, kb, "the seed is part of the key");
    let (mb, _) = cache.train(&p, &other).unwrap();
    // put B's (valid, checksummed) file where A's belongs
    std::fs::copy(cache.file_for(&kb).unwrap(), cache.file_for(&ka).unwrap()).unwrap();
    let (ma, o) = cache.train(&p, &small()).unwrap();
    assert!(
        matches!(&o, CacheOutcome::Rebuilt(why) if why.contains("stale")),
        "{o:?}"
    );
    let fresh = tailsit_aero::PropellerMetamodel::train(&p, &small()).unwrap();
    same(&fresh, &ma);
    let (x, y) = (ma.eval(700.0, 5.0, 3.0), mb.eval(700.0, 5.0, 3.0));
    assert_ne!(x.thrust_n, y.thrust_n);
}

#[test]
fn key_follows_the_propeller_and_every_setting() {
    let p = prop();
    let k0 = MetamodelCache::key(&p, &small());
    assert_eq!(k0, MetamodelCache::key(&prop(), &small()));
    let variants = [
        MetamodelSettings {
            samples: 151,
            ..small()
        },
        MetamodelSettings {
            max_centres: 31,
            ..small()
        },
        MetamodelSettings {
            spread: 0.51,
            ..small()
        },
        MetamodelSettings {
            omega_rad_s: [250.0, 1001.0],
            ..small()
        },
        MetamodelSettings {
            u_p_m_s: [-5.0, 25.0],
            ..small()
        },
        MetamodelSettings {
            w_p_max_m_s: 21.0,
            ..small()
        },
        MetamodelSettings {
            rho_kg_m3: 1.2,
            ..small()
        },
        MetamodelSettings {
            rcond: 1e-7,
            ..small()
        },
        MetamodelSettings {
            tail_degree: 1,
            ..small()
        },
        MetamodelSettings {
            slab_samples: 40,
            ..small()
        },
        MetamodelSettings {
            slab_w_p_max_m_s: 5.0,
            ..small()
        },
        MetamodelSettings {
            inflow_ratio_max: Some(0.35),
            ..small()
        },
        MetamodelSettings {
            inflow_ratio_max: None,
            ..small()
        },
    ];
    for v in variants {
        assert_ne!(MetamodelCache::key(&p, &v), k0, "{v:?}");
    }
    let bigger = Propeller::from_stations(
        "x",
        0.3,
        2,
        &[0.2, 0.6, 1.0],
        &[0.15, 0.15, 0.1],
        &[30.0, 20.0, 12.0],
        0.0,
        std::sync::Arc::new(
            tailsit_aero::SectionData::from_file(bundle::path("airfoils/naca4412_re100k.csv"))
                .unwrap(),
        ),
    )
    .unwrap();
    assert_ne!(MetamodelCache::key(&bigger, &small()), k0);
}

#[test]
fn an_unwritable_cache_still_gives_the_model() {
    let dir = tempfile::tempdir().unwrap();
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, b"x").unwrap();
    // a cache folder below a regular file cannot be created
    let cache = MetamodelCache::at(blocker.join("sub"));
    let (m, o) = cache.train(&prop(), &small()).unwrap();
    assert!(matches!(o, CacheOutcome::NotStored(_)), "{o:?}");
    assert!(m.eval(600.0, 0.0, 0.0).thrust_n > 0.0);
    let (_, o) = MetamodelCache::disabled().train(&prop(), &small()).unwrap();
    assert_eq!(o, CacheOutcome::Disabled);
}
