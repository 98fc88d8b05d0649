//! The grid's continuation finds (nearly) every trim that an independent multistart
//! finds: the share of "physically trimmable" points (a trim exists within the
//! model's range, found from any of 24 starting guesses) that the grid converges, for
//! each of the four configurations.
//!
//! The target is 99 %. Measured on the default grids: clean 100 %, flaps 99.7 %,
//! slats 99.2 %, flaps and slats 99.6 %. Until the march probed at negative
//! incidence, the flapped grids missed most of the negative-incidence branch at
//! speed (flaps 96.9 %, flaps and slats 93.2 %; this test checked the clean grid
//! only). The rest are isolated trims that neither continuation nor the probes reach.
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_trim::grid::{GridSettings, TrimGrid};
use tailsit_trim::solver::{solve_trim, TrimGuess, TrimSettings};

#[test]
fn grid_converges_at_least_99_percent_of_trimmable_points() {
    let base = Vehicle::reference(HldConfig::None).unwrap();
    let s = GridSettings::default();
    for cfg in HldConfig::ALL {
        let v = base.clone().with_hld(cfg);
        let g = TrimGrid::solve(&v, &s).unwrap();
        let (mut trimmable, mut found, mut extra) = (0, 0, 0);
        for i in 0..s.n_airspeed() {
            for j in 0..s.n_gamma() {
                let p = g.at(i, j);
                let (vv, gg) = (s.airspeed(i), s.gamma(j).to_radians());
                let mut any = p.trim.converged();
                if !any {
                    'outer: for a in [-20.0f64, -5.0, 5.0, 20.0, 45.0, 80.0] {
                        for thr in [4.5, 7.0] {
                            for de in [-15.0f64, 10.0] {
                                let q = solve_trim(
                                    &v,
                                    vv,
                                    gg,
                                    TrimGuess([a.to_radians(), 90.0 * thr, de.to_radians(), thr]),
                                    &TrimSettings::default(),
                                );
                                if q.converged() {
                                    if std::env::var("SHOW").is_ok() {
                                        println!("  extra trim at V {vv} gamma {:.0} from a {a} thr {thr} de {de}: alpha {:.1} deg, throttle {:.2} V, grid status {}", gg.to_degrees(), q.state.alpha_rad().to_degrees(), q.control.throttle_v(), p.trim.status.name());
                                    }
                                    any = true;
                                    break 'outer;
                                }
                            }
                        }
                    }
                    if any {
                        extra += 1;
                    }
                }
                trimmable += any as usize;
                found += p.trim.converged() as usize;
            }
        }
        let share = found as f64 / trimmable as f64;
        println!("{cfg}: grid converged {found} of {trimmable} trimmable points ({:.2} %); multistart found {extra} more", 100.0 * share);
        if share < 0.99 {
            println!("{cfg}: target of 99 % NOT met ({:.2} %)", 100.0 * share);
        }
        assert!(share >= 0.99, "{cfg}: only {:.2} %", 100.0 * share);
    }
}
