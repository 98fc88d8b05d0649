//! MCAP logging of trajectories for Foxglove.
//!
//! Channels (JSON encoding, JSON-schema schemas): `/state`, `/controls`, `/forces`,
//! `/diagnostics`, (closed-loop flights) `/setpoint` and `/wind`, and `/pose` as
//! `foxglove.FrameTransform` (parent `world`, child
//! `tailsit`; world frame x east (horizontal flight direction), z up, the vehicle's
//! pitch about the world y axis) so the flight plays back in the 3D panel. Log time
//! is simulation time in nanoseconds. The file goes through [`crate::atomic::AtomicFile`];
//! [`McapLog::finish`] writes the summary and index, and is also what a failing run
//! calls before reporting its error, so the file is always complete.
use crate::atomic::AtomicFile;
use mcap::records::MessageHeader;
use serde_json::json;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use tailsit_dynamics::sim::Sample;

const FRAME_TRANSFORM_SCHEMA: &str = r#"{"title":"foxglove.FrameTransform","type":"object","properties":{"timestamp":{"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}},"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},"rotation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}}"#;

fn object_schema(title: &str, fields: &[&str]) -> String {
    let props: serde_json::Map<String, serde_json::Value> = fields
        .iter()
        .map(|f| (f.to_string(), json!({"type": "number"})))
        .collect();
    json!({"title": title, "type": "object", "properties": props}).to_string()
}

const STATE_FIELDS: [&str; 8] = [
    "u_m_s",
    "w_m_s",
    "theta_deg",
    "q_deg_s",
    "x_m",
    "h_m",
    "omega_rad_s",
    "airspeed_m_s",
];
const CONTROL_FIELDS: [&str; 2] = ["elevator_deg", "throttle_v"];
const FORCE_FIELDS: [&str; 4] = ["x_force_n", "z_force_n", "pitch_moment_nm", "thrust_n"];
const DIAG_FIELDS: [&str; 8] = [
    "alpha_deg",
    "gamma_deg",
    "alpha_wing_immersed_deg",
    "alpha_tail_deg",
    "motor_current_a",
    "electrical_power_w",
    "climb_rate_m_s",
    "q_immersed_pa",
];

const SETPOINT_FIELDS: [&str; 10] = [
    "u_m_s",
    "w_m_s",
    "theta_deg",
    "q_deg_s",
    "h_m",
    "omega_rad_s",
    "airspeed_m_s",
    "airspeed_error_m_s",
    "altitude_error_m",
    "pitch_error_deg",
];
const WIND_FIELDS: [&str; 4] = [
    "wind_x_m_s",
    "wind_up_m_s",
    "ground_vx_m_s",
    "ground_vup_m_s",
];

/// An MCAP trajectory log.
pub struct McapLog {
    file: Option<AtomicFile>,
    writer: Option<mcap::Writer<BufWriter<File>>>,
    channels: Vec<u16>,
    seq: u32,
}

impl std::fmt::Debug for McapLog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "McapLog(seq {})", self.seq)
    }
}

/// Errors of the MCAP log.
#[derive(Debug, thiserror::Error)]
pub enum McapLogError {
    /// File error.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// MCAP error.
    #[error("mcap: {0}")]
    Mcap(#[from] mcap::McapError),
}

impl McapLog {
    /// Opens a log that will appear at `path` when finished.
    pub fn create(path: &Path) -> Result<Self, McapLogError> {
        Self::create_with(path, false)
    }

    /// A log with two more channels for closed-loop flights: `/setpoint` (the
    /// reference state the controller tracks) and `/wind` (earth-axis wind and the
    /// ground velocity), written by [`McapLog::log_closed_loop`], so Foxglove can plot
    /// the tracking error.
    pub fn create_closed_loop(path: &Path) -> Result<Self, McapLogError> {
        Self::create_with(path, true)
    }

    fn create_with(path: &Path, closed_loop: bool) -> Result<Self, McapLogError> {
        let mut file = AtomicFile::create(path)?;
        let opts = mcap::WriteOptions::new().compression(None).profile("");
        let mut w = mcap::Writer::with_options(file.take_writer(), opts)?;
        let mut ch = Vec::new();
        let mut specs: Vec<(&str, String, &str)> = vec![
            (
                "tailsit.State",
                object_schema("tailsit.State", &STATE_FIELDS),
                "/state",
            ),
            (
                "tailsit.Controls",
                object_schema("tailsit.Controls", &CONTROL_FIELDS),
                "/controls",
            ),
            (
                "tailsit.Forces",
                object_schema("tailsit.Forces", &FORCE_FIELDS),
                "/forces",
            ),
            (
                "tailsit.Diagnostics",
                object_schema("tailsit.Diagnostics", &DIAG_FIELDS),
                "/diagnostics",
            ),
            (
                "foxglove.FrameTransform",
                FRAME_TRANSFORM_SCHEMA.to_string(),
                "/pose",
            ),
        ];
        if closed_loop {
            specs.push((
                "tailsit.Setpoint",
                object_schema("tailsit.Setpoint", &SETPOINT_FIELDS),
                "/setpoint",
            ));
            specs.push((
                "tailsit.Wind",
                object_schema("tailsit.Wind", &WIND_FIELDS),
                "/wind",
            ));
        }
        for (name, schema, topic) in specs.iter() {
            let sid = w.add_schema(name, "jsonschema", schema.as_bytes())?;
            ch.push(w.add_channel(sid, topic, "json", &BTreeMap::new())?);
        }
        Ok(McapLog {
            file: Some(file),
            writer: Some(w),
            channels: ch,
            seq: 0,
        })
    }

    /// Logs one sample on every channel.
    pub fn log(&mut self, s: &Sample) -> Result<(), McapLogError> {
        let Some(w) = self.writer.as_mut() else {
            return Ok(());
        };
        let t_ns = (s.time_s.max(0.0) * 1e9).round() as u64;
        let x = &s.state;
        let d = &s.diag;
        let msgs = [
            json!({"u_m_s": x.u_m_s(), "w_m_s": x.w_m_s(), "theta_deg": x.theta_rad().to_degrees(), "q_deg_s": x.q_rad_s().to_degrees(), "x_m": x.x_m(), "h_m": x.h_m(), "omega_rad_s": x.omega_rad_s(), "airspeed_m_s": x.airspeed_m_s()}),
            json!({"elevator_deg": s.control.elevator_rad().to_degrees(), "throttle_v": s.control.throttle_v()}),
            json!({"x_force_n": d.x_force_n, "z_force_n": d.z_force_n, "pitch_moment_nm": d.pitch_moment_nm, "thrust_n": d.thrust_n}),
            json!({"alpha_deg": x.alpha_rad().to_degrees(), "gamma_deg": x.gamma_rad().to_degrees(), "alpha_wing_immersed_deg": d.alpha_wing_immersed_rad.to_degrees(), "alpha_tail_deg": d.alpha_tail_rad.to_degrees(), "motor_current_a": d.motor_current_a, "electrical_power_w": d.electrical_power_w, "climb_rate_m_s": x.climb_rate_m_s(), "q_immersed_pa": d.q_immersed_pa}),
            {
                // nose along world x at theta = 0; positive theta pitches the nose up,
                // a rotation of -theta about world y (x east, y north, z up)
                let half = -0.5 * x.theta_rad();
                json!({"timestamp": {"sec": t_ns / 1_000_000_000, "nsec": t_ns % 1_000_000_000}, "parent_frame_id": "world", "child_frame_id": "tailsit",
                       "translation": {"x": x.x_m(), "y": 0.0, "z": x.h_m()}, "rotation": {"x": 0.0, "y": half.sin(), "z": 0.0, "w": half.cos()}})
            },
        ];
        for (c, m) in self.channels.iter().zip(msgs.iter()) {
            let data = m.to_string();
            w.write_to_known_channel(
                &MessageHeader {
                    channel_id: *c,
                    sequence: self.seq,
                    log_time: t_ns,
                    publish_time: t_ns,
                },
                data.as_bytes(),
            )?;
        }
        self.seq += 1;
        Ok(())
    }

    /// Logs one closed-loop sample: the five channels of [`McapLog::log`], then the
    /// setpoint and the wind (a log made by [`McapLog::create_closed_loop`]; on another
    /// log only the five are written).
    pub fn log_closed_loop(
        &mut self,
        s: &Sample,
        reference: &tailsit_dynamics::State,
        wind_m_s: [f64; 2],
        ground_velocity_m_s: [f64; 2],
    ) -> Result<(), McapLogError> {
        let seq = self.seq;
        self.log(s)?;
        let (Some(w), true) = (self.writer.as_mut(), self.channels.len() == 7) else {
            return Ok(());
        };
        let t_ns = (s.time_s.max(0.0) * 1e9).round() as u64;
        let r = reference;
        let msgs = [
            json!({"u_m_s": r.u_m_s(), "w_m_s": r.w_m_s(), "theta_deg": r.theta_rad().to_degrees(), "q_deg_s": r.q_rad_s().to_degrees(), "h_m": r.h_m(), "omega_rad_s": r.omega_rad_s(), "airspeed_m_s": r.airspeed_m_s(),
                   "airspeed_error_m_s": s.state.airspeed_m_s() - r.airspeed_m_s(), "altitude_error_m": s.state.h_m() - r.h_m(), "pitch_error_deg": (s.state.theta_rad() - r.theta_rad()).to_degrees()}),
            json!({"wind_x_m_s": wind_m_s[0], "wind_up_m_s": wind_m_s[1], "ground_vx_m_s": ground_velocity_m_s[0], "ground_vup_m_s": ground_velocity_m_s[1]}),
        ];
        for (c, m) in self.channels[5..].iter().zip(msgs.iter()) {
            w.write_to_known_channel(
                &MessageHeader {
                    channel_id: *c,
                    sequence: seq,
                    log_time: t_ns,
                    publish_time: t_ns,
                },
                m.to_string().as_bytes(),
            )?;
        }
        Ok(())
    }

    /// Writes the summary and index and moves the file into place.
    pub fn finish(mut self) -> Result<(), McapLogError> {
        if let Some(mut w) = self.writer.take() {
            w.finish()?;
            drop(w);
        }
        if let Some(f) = self.file.take() {
            f.commit_taken()?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tailsit_dynamics::sim::{simulate, ControlSchedule, SimSettings};
    use tailsit_dynamics::Vehicle;
    use tailsit_trim::solver::{default_guess, solve_trim, TrimSettings};

    /// The same trajectory logged twice gives the same bytes: the summary section's
    /// schemas and channels in the order of their ids (mcap 0.24 wrote them in a
    /// `HashMap`'s randomly seeded order, so two runs of one build differed there).
    #[test]
    fn the_same_trajectory_gives_the_same_file() {
        let v = Vehicle::reference(Default::default()).unwrap();
        let p = solve_trim(
            &v,
            12.0,
            0.0,
            default_guess(&v, 12.0),
            &TrimSettings::default(),
        );
        assert!(p.converged());
        let settings = SimSettings {
            duration_s: 0.05,
            ..Default::default()
        };
        let mut samples = Vec::new();
        simulate(
            &v,
            &p.state,
            &ControlSchedule::constant(p.control),
            &settings,
            &mut |s| samples.push(*s),
        )
        .unwrap();
        let dir = tempfile::tempdir().unwrap();
        let write = |k: usize| {
            let path = dir.path().join(format!("run{k}.mcap"));
            let mut m = McapLog::create(&path).unwrap();
            for s in &samples {
                m.log(s).unwrap();
            }
            m.finish().unwrap();
            std::fs::read(&path).unwrap()
        };
        let first = write(0);
        assert!(first.len() > 1000);
        for k in 1..6 {
            assert!(write(k) == first, "log {k} differs from the first");
        }
    }
}
