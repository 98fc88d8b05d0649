//! Static margin of a vehicle over the level-flight speed range, and its change with a
//! CG shift: `cargo run --release -p tailsit-trim --example static_margin -- [FILE] [SHIFT_M]`.
use tailsit_dynamics::Vehicle;
use tailsit_trim::{static_margin, trim_from_hover, TrimSettings};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let v = match args.get(1).filter(|a| !a.is_empty() && *a != "-") {
        Some(f) => Vehicle::from_file(f).unwrap(),
        None => Vehicle::reference(Default::default()).unwrap(),
    };
    let shifts: Vec<f64> = args
        .get(2)
        .map(|s| s.split(',').map(|x| x.parse().unwrap()).collect())
        .unwrap_or_else(|| vec![0.0]);
    for dx in shifts {
        // moving the CG forward by dx moves every component aft by dx relative to it
        let mut spec = v.spec.clone();
        spec.move_cg_forward(dx);
        let veh = Vehicle::build(spec, &v.source).unwrap();
        let mut line = format!("CG shift {dx:+.3} m:");
        for speed in [8.0, 9.0, 10.0, 11.0, 12.0, 14.0, 16.0, 18.0, 20.0] {
            let p = trim_from_hover(&veh, speed, 0.0, &TrimSettings::default());
            let sm = static_margin(&veh, &p);
            line += &format!(
                "  {speed} m/s SM {:.1} % (alpha {:.1}, de {:.1})",
                100.0 * sm,
                p.state.alpha_rad().to_degrees(),
                p.control.elevator_rad().to_degrees()
            );
        }
        println!("{line}");
    }
}
