//! The wind field: Dryden turbulence against its analytic spectra and variances (a long
//! seeded run), reproducibility by seed, the 1-cosine gust, the shear gradient, and
//! the equations of motion in wind (a steady wind only moves the ground track; a
//! trim in steady wind is the no-wind trim shifted by the wind).
use tailsit_aero::HldConfig;
use tailsit_dynamics::wind::*;
use tailsit_dynamics::{Control, Dynamics, State, Vehicle};

fn dryden(seed: u64, duration_s: f64) -> Turbulence {
    Turbulence::generate(&TurbulenceSettings {
        intensity: Intensity::Moderate,
        altitude_m: 10.0,
        airspeed_m_s: 10.0,
        seed,
        duration_s,
        step_s: 0.01,
    })
    .unwrap()
}

/// Welch estimate (Hann, no overlap) of the one-sided PSD per rad/s at bin `j` of
/// segments of `m` samples.
fn welch(x: &[f64], dt: f64, m: usize, bins: &[usize]) -> Vec<f64> {
    let win: Vec<f64> = (0..m)
        .map(|k| 0.5 - 0.5 * (std::f64::consts::TAU * k as f64 / m as f64).cos())
        .collect();
    let u: f64 = win.iter().map(|w| w * w).sum();
    let segs = x.len() / m;
    bins.iter()
        .map(|&j| {
            let mut acc = 0.0;
            for s in 0..segs {
                let seg = &x[s * m..(s + 1) * m];
                let mean = seg.iter().sum::<f64>() / m as f64;
                let (mut re, mut im) = (0.0, 0.0);
                for (k, v) in seg.iter().enumerate() {
                    let ph = std::f64::consts::TAU * (j * k) as f64 / m as f64;
                    re += (v - mean) * win[k] * ph.cos();
                    im -= (v - mean) * win[k] * ph.sin();
                }
                acc += (re * re + im * im) * 2.0 * dt / u;
            }
            acc / segs as f64 / std::f64::consts::TAU
        })
        .collect()
}

#[test]
fn dryden_spectra_and_variances_match_the_standard() {
    let t = dryden(7, 2.0f64.powi(20) * 0.01);
    let (su, sw, lu, lw) = dryden_scales(Intensity::Moderate, 10.0);
    let v = 10.0;
    let var = |x: &[f64]| {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / x.len() as f64
    };
    println!(
        "sigma_u {:.3} (standard {su:.3}), sigma_w {:.3} (standard {sw:.3})",
        var(&t.u_m_s).sqrt(),
        var(&t.w_m_s).sqrt()
    );
    // ~1500 (u) and ~10000 (w) correlation times in the run: statistical error ~4 % and ~1.5 %
    assert!((var(&t.u_m_s).sqrt() / su - 1.0).abs() < 0.08);
    assert!((var(&t.w_m_s).sqrt() / sw - 1.0).abs() < 0.04);
    let m = 8192;
    let dw = std::f64::consts::TAU / (m as f64 * 0.01);
    let bins: Vec<usize> = (2..=80).collect();
    let pu = welch(&t.u_m_s, 0.01, m, &bins);
    let pw = welch(&t.w_m_s, 0.01, m, &bins);
    let phi_u =
        |w: f64| su * su * 2.0 * lu / (std::f64::consts::PI * v) / (1.0 + (lu * w / v).powi(2));
    let phi_w = |w: f64| {
        let x = (lw * w / v).powi(2);
        sw * sw * lw / (std::f64::consts::PI * v) * (1.0 + 3.0 * x) / (1.0 + x).powi(2)
    };
    // bands of 8 bins (128 segments each; Hann-correlated neighbours): ~4.5 % statistical
    // error per band, so 12 % is about 2.7 standard errors
    for (name, est, phi) in [
        ("u", &pu, &phi_u as &dyn Fn(f64) -> f64),
        ("w", &pw, &phi_w),
    ] {
        for band in bins.chunks(8).zip(est.chunks(8)) {
            let ratio: f64 = band
                .0
                .iter()
                .zip(band.1)
                .map(|(j, p)| p / phi(*j as f64 * dw))
                .sum::<f64>()
                / band.0.len() as f64;
            println!(
                "{name}: {:.2}..{:.2} rad/s estimate/analytic {ratio:.3}",
                band.0[0] as f64 * dw,
                *band.0.last().unwrap() as f64 * dw
            );
            assert!(
                (ratio - 1.0).abs() < 0.12,
                "{name} band at {} rad/s: {ratio}",
                band.0[0] as f64 * dw
            );
        }
    }
}

#[test]
fn turbulence_is_reproducible_by_seed_and_interpolates() {
    let a = dryden(3, 20.0);
    let b = dryden(3, 20.0);
    let c = dryden(4, 20.0);
    assert_eq!(a, b);
    assert_ne!(a.u_m_s, c.u_m_s);
    // linear between samples, slope = the difference quotient
    let (w0, r0) = a.at(0.105);
    approx::assert_relative_eq!(
        w0[0],
        0.5 * (a.u_m_s[10] + a.u_m_s[11]),
        max_relative = 1e-12
    );
    approx::assert_relative_eq!(
        r0[1],
        (a.w_m_s[11] - a.w_m_s[10]) / 0.01,
        max_relative = 1e-9
    );
    assert!(Turbulence::generate(&TurbulenceSettings {
        airspeed_m_s: 0.0,
        ..a.settings
    })
    .is_err());
}

#[test]
fn gust_and_shear() {
    let w = Wind {
        gusts: vec![Gust {
            start_s: 1.0,
            half_length_s: 0.5,
            peak_m_s: [0.0, 3.0],
        }],
        ..Default::default()
    };
    assert_eq!(w.at(0.9, 0.0).wind_m_s, [0.0, 0.0]);
    approx::assert_relative_eq!(w.at(1.5, 0.0).wind_m_s[1], 3.0, max_relative = 1e-12);
    approx::assert_relative_eq!(w.at(1.25, 0.0).wind_m_s[1], 1.5, max_relative = 1e-12);
    assert_eq!(w.at(2.1, 0.0).wind_m_s, [0.0, 0.0]);
    let h = 1e-6;
    let fd = (w.at(1.2 + h, 0.0).wind_m_s[1] - w.at(1.2 - h, 0.0).wind_m_s[1]) / (2.0 * h);
    approx::assert_relative_eq!(w.at(1.2, 0.0).rate_m_s2[1], fd, max_relative = 1e-6);
    let s = Wind {
        steady_m_s: [-6.0, 0.0],
        shear_reference_height_m: Some(10.0),
        ground_offset_m: 10.0,
        ..Default::default()
    };
    approx::assert_relative_eq!(s.at(0.0, 0.0).wind_m_s[0], -6.0, max_relative = 1e-12);
    assert!(s.at(0.0, -9.0).wind_m_s[0].abs() < 6.0 * 0.8);
    let fd = (s.at(0.0, 2.0 + h).wind_m_s[0] - s.at(0.0, 2.0 - h).wind_m_s[0]) / (2.0 * h);
    approx::assert_relative_eq!(s.at(0.0, 2.0).shear_1_s[0], fd, max_relative = 1e-6);
}

/// A steady wind leaves the air-relative dynamics alone and adds itself to the ground
/// track: the no-wind trim is a trim in the wind, moving over the ground at the air
/// velocity plus the wind (hover in a 6 m/s headwind = level flight at 6 m/s).
#[test]
fn steady_wind_trim_is_the_no_wind_trim_shifted() {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let trim = tailsit_trim_free_level(&v, 6.0);
    let wind = Wind::steady(-6.0, 0.0);
    let (calm, _) = v.derivative(&trim.0, &trim.1);
    let (windy, _) = derivative_in_wind(&v, &wind, 0.0, &trim.0, &trim.1);
    for i in [0, 1, 2, 3, 6] {
        assert_eq!(calm.0[i], windy.0[i]);
    }
    approx::assert_relative_eq!(windy.0[4], calm.0[4] - 6.0, max_relative = 1e-12);
    assert!(windy.0[4].abs() < 1e-8, "ground speed {}", windy.0[4]);
    approx::assert_relative_eq!(windy.0[5], calm.0[5], epsilon = 1e-12);
}

/// A level trim at `v` m/s found by Newton on (alpha, omega, elevator, throttle) with
/// forward differences: kept local so this crate's tests do not depend on trim.
fn tailsit_trim_free_level(v: &Vehicle, speed: f64) -> (State, Control) {
    let mut z = [0.5f64, 450.0, -0.2, 5.0];
    let res = |z: &[f64; 4]| {
        let x = State::new(
            speed * z[0].cos(),
            speed * z[0].sin(),
            z[0],
            0.0,
            0.0,
            0.0,
            z[1],
        );
        let u = Control::new(z[2], z[3]);
        let d = v.derivative(&x, &u).0 .0;
        [d[0], d[1], d[3], d[6] * 1e-3]
    };
    for _ in 0..50 {
        let r = res(&z);
        if r.iter().all(|x| x.abs() < 1e-11) {
            break;
        }
        let mut j = nalgebra::Matrix4::zeros();
        for k in 0..4 {
            let mut zp = z;
            let h = 1e-7 * z[k].abs().max(1.0);
            zp[k] += h;
            let rp = res(&zp);
            for i in 0..4 {
                j[(i, k)] = (rp[i] - r[i]) / h;
            }
        }
        let step = j.lu().solve(&nalgebra::Vector4::from(r)).unwrap();
        for k in 0..4 {
            z[k] -= step[k];
        }
    }
    let x = State::new(
        speed * z[0].cos(),
        speed * z[0].sin(),
        z[0],
        0.0,
        0.0,
        0.0,
        z[1],
    );
    let u = Control::new(z[2], z[3]);
    let r = res(&z);
    assert!(r.iter().all(|x| x.abs() < 1e-9), "no trim: {r:?}");
    (x, u)
}

/// The tabulated propeller model (`PropellerModelKind::Table`) against the metamodel it
/// tabulates, through the whole model: state derivatives at hover, in the transition
/// and in fast flight agree to 1e-3 of their scale, and a 2 s simulation from a trim
/// stays within 1 cm and 1e-3 rad of the metamodel's.
#[test]
fn table_propeller_model_agrees_with_the_metamodel() {
    use tailsit_dynamics::spec::PropellerModelKind;
    let m = Vehicle::reference(HldConfig::None).unwrap();
    let t = m
        .clone()
        .with_propeller_model(PropellerModelKind::Table)
        .unwrap();
    assert_eq!(t.spec.propulsion.model, PropellerModelKind::Table);
    for x in [
        State::new(0.0, 0.0, 1.38, 0.0, 0.0, 0.0, 580.0),
        State::new(6.0, 3.0, 0.6, 0.1, 0.0, 0.0, 500.0),
        State::new(16.0, 0.8, 0.05, 0.0, 0.0, 0.0, 450.0),
    ] {
        let u = Control::new(0.02, 5.5);
        let (a, _) = m.derivative(&x, &u);
        let (b, _) = t.derivative(&x, &u);
        let scale = [10.0, 10.0, 1.0, 10.0, 10.0, 10.0, 100.0];
        for i in 0..7 {
            assert!(
                (a.0[i] - b.0[i]).abs() < 1e-3 * scale[i],
                "{i}: {} vs {}",
                a.0[i],
                b.0[i]
            );
        }
    }
    let x0 = tailsit_trim_free_level(&m, 6.0);
    let run = |v: &Vehicle| {
        let mut last = x0.0;
        tailsit_dynamics::sim::simulate(
            v,
            &x0.0,
            &tailsit_dynamics::sim::ControlSchedule::constant(x0.1),
            &tailsit_dynamics::sim::SimSettings {
                duration_s: 2.0,
                ..Default::default()
            },
            &mut |s| last = s.state,
        )
        .unwrap();
        last
    };
    let (a, b) = (run(&m), run(&t));
    println!("2 s from the 6 m/s trim: metamodel {a}, table {b}");
    assert!((a.h_m() - b.h_m()).abs() < 0.01 && (a.x_m() - b.x_m()).abs() < 0.01);
    assert!((a.theta_rad() - b.theta_rad()).abs() < 1e-3);
}
