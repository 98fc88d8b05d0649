//! `tailsit vehicle show` and `tailsit vehicle new DIR`.
use crate::common::{input, load_vehicle, Failure, VehicleArgs};
use clap::Subcommand;
use std::path::PathBuf;

#[derive(Subcommand, Debug)]
pub(crate) enum VehicleCmd {
    /// Print the resolved vehicle file: every parameter, units in the names, table
    /// paths resolved.
    Show {
        #[command(flatten)]
        vehicle: VehicleArgs,
    },
    /// Write the reference vehicle and its tables into DIR as editable files
    /// (DIR/vehicle.toml, DIR/airfoils, DIR/propellers): the start of your own design.
    New {
        /// Folder to write into (created; existing files are never overwritten).
        dir: PathBuf,
    },
}

pub(crate) fn run_vehicle(cmd: VehicleCmd) -> Result<(), Failure> {
    match cmd {
        VehicleCmd::Show { vehicle } => {
            let v = load_vehicle(&vehicle)?;
            let text =
                tailsit_io::vehicle_files::resolved_toml(&v.spec, &v.source).map_err(input)?;
            say!("# {} (resolved from {})", v.spec.name, v.source.display());
            say!(
                "# gear and other components: C_D {:.4} on the wing area{}",
                v.spec.gear.cd_on_wing_area(v.wing_area_m2()),
                if v.spec.gear.components.is_empty() {
                    ""
                } else {
                    " (built up from [[gear.components]])"
                }
            );
            say!("{}", text.trim_end());
        }
        VehicleCmd::New { dir } => {
            let files = tailsit_io::vehicle_files::write_reference_vehicle(&dir).map_err(input)?;
            for f in &files {
                say!("wrote {}", f.display());
            }
            say!(
                "edit {} and run: tailsit trim --vehicle {}",
                dir.join("vehicle.toml").display(),
                dir.join("vehicle.toml").display()
            );
        }
    }
    Ok(())
}
