//! `N` model evaluations of one kind at 16 states along a level-flight family (2..17
//! m/s, -10..35 deg, q = `Q`), for instruction counts (`valgrind --tool=callgrind`,
//! the difference of two `N`) and timings that rules compare build against build.
//!
//! `N=3000 MODE=value|dual4|dual4trim|dual1|dual2 cargo run --release -p tailsit-dynamics --example eval_loop`
//! (`PROP=table`: the propeller tabulated, `--propeller table`)
use num_dual::DualNum;
use tailsit_aero::HldConfig;
use tailsit_dynamics::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = std::env::var("N")?.parse()?;
    let mode = std::env::var("MODE")?;
    let q: f64 = std::env::var("Q").map_or(Ok(0.0), |v| v.parse())?;
    let mut v = Vehicle::reference(HldConfig::None)?;
    if std::env::var("PROP").as_deref() == Ok("table") {
        v = v.with_propeller_model(spec::PropellerModelKind::Table)?;
    }
    let states: Vec<([f64; 7], [f64; 2])> = (0..16)
        .map(|k| {
            let sp = 2.0 + k as f64;
            let a = (-10.0 + 3.0 * k as f64).to_radians();
            let x = [
                sp * a.cos(),
                sp * a.sin(),
                a,
                q,
                0.0,
                0.0,
                400.0 + 10.0 * k as f64,
            ];
            (x, [0.05, 6.0])
        })
        .collect();
    let mut acc = 0.0;
    for i in 0..n {
        let (x, c) = states[i % 16];
        acc += match mode.as_str() {
            "value" => v.derivative(&State(x.into()), &Control(c.into())).0 .0[0],
            "dual4" => {
                let x4: [Dual4; 7] = std::array::from_fn(|k| {
                    let d = Dual4::from_re(x[k]);
                    if k < 4 {
                        d.derivative(k)
                    } else {
                        d
                    }
                });
                let c4: [Dual4; 2] = std::array::from_fn(|k| Dual4::from_re(c[k]));
                v.derivative_dual4(&x4, &c4).0[0].re
            }
            "dual4trim" => {
                // as the trim seeds them: alpha (U, W, theta), omega, elevator, throttle
                let (sp, a) = ((x[0] * x[0] + x[1] * x[1]).sqrt(), x[2]);
                let da: Dual4 = Dual4::from_re(a).derivative(0);
                let x4: [Dual4; 7] = [
                    da.cos() * sp,
                    da.sin() * sp,
                    da,
                    Dual4::from_re(x[3]),
                    Dual4::from_re(x[4]),
                    Dual4::from_re(x[5]),
                    Dual4::from_re(x[6]).derivative(1),
                ];
                let c4: [Dual4; 2] =
                    std::array::from_fn(|k| Dual4::from_re(c[k]).derivative(2 + k));
                v.derivative_dual4(&x4, &c4).0[0].re
            }
            "dual2" => {
                let x2: [Dual2; 7] = std::array::from_fn(|k| Dual2::from_re(x[k]).derivative(k));
                let c2: [Dual2; 2] =
                    std::array::from_fn(|k| Dual2::from_re(c[k]).derivative(7 + k));
                v.state_derivative_dual2(&x2, &c2)[0].re
            }
            "dual2diag" => {
                let x2: [Dual2; 7] = std::array::from_fn(|k| Dual2::from_re(x[k]).derivative(k));
                let c2: [Dual2; 2] =
                    std::array::from_fn(|k| Dual2::from_re(c[k]).derivative(7 + k));
                v.derivative_dual2(&x2, &c2).1.alpha_tail_rad.re
            }
            "dual1" => {
                // as a shooting interval's stages see them: every state and control
                // carrying its own direction and a share of the three others (the
                // interval's rates and final time)
                let seed = |val: f64, k: usize| {
                    Dual1::from_re(val).derivative(k)
                        + Dual1::from_re(0.0).derivative(9 + k % 3) * 0.5
                };
                let x1: [Dual1; 7] = std::array::from_fn(|k| seed(x[k], k));
                let c1: [Dual1; 2] = std::array::from_fn(|k| seed(c[k], 7 + k));
                v.state_derivative_dual(&x1, &c1)[0].re
            }
            m => return Err(format!("MODE {m}: value, dual4, dual4trim, dual1 or dual2").into()),
        };
    }
    println!("{acc}");
    Ok(())
}
