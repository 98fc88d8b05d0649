//! The model interface every consumer uses: the [`Dynamics`] trait (state
//! derivative, diagnostics, flight limits and scales), the [`Diagnostics`] of one
//! evaluation and the [`ModelSwitches`]. The built vehicle is
//! [`crate::vehicle::Vehicle`]; its force build-up is in [`crate::forces`] and its
//! equations of motion in [`crate::eom`].
use crate::state::{Control, State, StateDerivative};
pub use crate::vehicle::{reference_vehicle_path, Vehicle};
use nalgebra::{SMatrix, SVector};
use tailsit_aero::real::{gradient, Dual2SVec64};
use tailsit_aero::Real;

/// Everything a solver may want to know about one model evaluation (SI units), in the
/// model's scalar (`f64`, or dual numbers carrying derivatives).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Diagnostics<T = f64> {
    /// Airspeed at the CG, m/s.
    pub airspeed_m_s: T,
    /// Free-stream angle of attack at the CG, rad.
    pub alpha_rad: T,
    /// Free-stream (non-immersed) main-wing angle of attack incl. incidence, rad.
    pub alpha_wing_free_rad: T,
    /// Immersed main-wing angle of attack incl. incidence (area-weighted over
    /// propellers), rad; blended into the free wing's below 10 % immersion
    /// ([`crate::forces::IMMERSED_BLEND_FRACTION`]), the free wing's with none.
    pub alpha_wing_immersed_rad: T,
    /// Immersed horizontal-tail angle of attack, rad: local flow angle plus incidence,
    /// minus downwash (area-weighted over the immersed portions; blended into the free
    /// tail's below 10 % immersion, [`crate::forces::IMMERSED_BLEND_FRACTION`], the free
    /// tail's with none): the angle Table 2 limits. The elevator acts as a lift
    /// increment, not through this angle.
    pub alpha_tail_rad: T,
    /// Immersed horizontal-tail geometric angle of attack, rad (the same as
    /// `alpha_tail_rad` since the elevator is a lift increment; kept for the files that
    /// name it).
    pub alpha_tail_geometric_rad: T,
    /// Free (non-immersed) horizontal-tail angle of attack, rad.
    pub alpha_tail_free_rad: T,
    /// Downwash at the tail, rad.
    pub downwash_rad: T,
    /// Thrust of one propeller (mean over propellers), N.
    pub thrust_n: T,
    /// Propeller shaft torque (mean), N m.
    pub prop_torque_nm: T,
    /// Propeller in-plane force (mean), N.
    pub inplane_force_n: T,
    /// Induced velocity at the disk (mean), m/s.
    pub induced_velocity_m_s: T,
    /// Slipstream speed over the immersed main wing, m/s.
    pub slipstream_speed_m_s: T,
    /// Motor torque (per motor), N m.
    pub motor_torque_nm: T,
    /// Motor current (per motor), A.
    pub motor_current_a: T,
    /// Electrical power of all motors, W.
    pub electrical_power_w: T,
    /// Free-stream dynamic pressure, Pa.
    pub q_free_pa: T,
    /// Dynamic pressure on the immersed main wing, Pa.
    pub q_immersed_pa: T,
    /// Immersed fraction of the main-wing area.
    pub immersed_fraction: T,
    /// Immersed fraction of the horizontal-tail area (with the `skewed` slipstream path
    /// it falls as the crossflow carries the stream off the tail).
    pub tail_immersed_fraction: T,
    /// Body-axis aerodynamic + propulsive force X_a, N.
    pub x_force_n: T,
    /// Body-axis force Z_a, N.
    pub z_force_n: T,
    /// Pitching moment about the CG M_a, N m.
    pub pitch_moment_nm: T,
    /// Net roll torque reaction of the propellers, N m (zero for a counter-rotating pair).
    pub roll_torque_reaction_nm: T,
    /// Whether every propeller operating point lies inside the metamodel's training box.
    pub in_model_range: bool,
}

impl<T: Real> Diagnostics<T> {
    /// All quantities zero, `in_model_range` true.
    pub fn zeroed() -> Self {
        let z = T::cst(0.0);
        Diagnostics {
            airspeed_m_s: z,
            alpha_rad: z,
            alpha_wing_free_rad: z,
            alpha_wing_immersed_rad: z,
            alpha_tail_rad: z,
            alpha_tail_geometric_rad: z,
            alpha_tail_free_rad: z,
            downwash_rad: z,
            thrust_n: z,
            prop_torque_nm: z,
            inplane_force_n: z,
            induced_velocity_m_s: z,
            slipstream_speed_m_s: z,
            motor_torque_nm: z,
            motor_current_a: z,
            electrical_power_w: z,
            q_free_pa: z,
            q_immersed_pa: z,
            immersed_fraction: z,
            tail_immersed_fraction: z,
            x_force_n: z,
            z_force_n: z,
            pitch_moment_nm: z,
            roll_torque_reaction_nm: z,
            in_model_range: true,
        }
    }
}

impl<T> Diagnostics<T> {
    /// Each quantity mapped by `f` (e.g. to its real part or its gradient).
    pub fn map<U>(&self, f: impl Fn(&T) -> U) -> Diagnostics<U> {
        Diagnostics {
            airspeed_m_s: f(&self.airspeed_m_s),
            alpha_rad: f(&self.alpha_rad),
            alpha_wing_free_rad: f(&self.alpha_wing_free_rad),
            alpha_wing_immersed_rad: f(&self.alpha_wing_immersed_rad),
            alpha_tail_rad: f(&self.alpha_tail_rad),
            alpha_tail_geometric_rad: f(&self.alpha_tail_geometric_rad),
            alpha_tail_free_rad: f(&self.alpha_tail_free_rad),
            downwash_rad: f(&self.downwash_rad),
            thrust_n: f(&self.thrust_n),
            prop_torque_nm: f(&self.prop_torque_nm),
            inplane_force_n: f(&self.inplane_force_n),
            induced_velocity_m_s: f(&self.induced_velocity_m_s),
            slipstream_speed_m_s: f(&self.slipstream_speed_m_s),
            motor_torque_nm: f(&self.motor_torque_nm),
            motor_current_a: f(&self.motor_current_a),
            electrical_power_w: f(&self.electrical_power_w),
            q_free_pa: f(&self.q_free_pa),
            q_immersed_pa: f(&self.q_immersed_pa),
            immersed_fraction: f(&self.immersed_fraction),
            tail_immersed_fraction: f(&self.tail_immersed_fraction),
            x_force_n: f(&self.x_force_n),
            z_force_n: f(&self.z_force_n),
            pitch_moment_nm: f(&self.pitch_moment_nm),
            roll_torque_reaction_nm: f(&self.roll_torque_reaction_nm),
            in_model_range: self.in_model_range,
        }
    }
}

/// How many derivative directions the first-order dual evaluations of [`Dynamics`]
/// carry: enough for the largest consumer, one shooting interval of the transition
/// (nine augmented states, two control rates and the final time). Seeding fewer
/// leaves the other directions zero.
pub const NDIR: usize = 12;
/// How many directions the second-order duals ([`Dual2`]) carry: the transition's
/// element Hessians seed every variable of a shooting interval but the position and
/// the altitude, which enter neither the model nor a constraint row but linearly (the
/// element adds their only curvature, the objective's altitude term, itself), so ten;
/// any seven states and two controls fit too.
pub const NDIR2: usize = 10;
/// A first-order dual number over [`NDIR`] directions (value and gradient), its
/// derivative part always stored ([`tailsit_aero::dense_dual::DenseDual12`]: num-dual's
/// arithmetic without its optional parts).
pub type Dual1 = tailsit_aero::dense_dual::DenseDual12<f64>;
/// A second-order dual number over [`NDIR2`] directions (value, gradient, Hessian).
pub type Dual2 = Dual2SVec64<NDIR2>;

/// A first-order dual number over four directions: the trim's unknowns (or any
/// four-parameter sensitivity), three times cheaper than [`Dual1`]. Its derivative
/// part is always stored ([`tailsit_aero::dense_dual::DenseDual4`]: num-dual's
/// arithmetic without its optional parts).
pub type Dual4 = tailsit_aero::dense_dual::DenseDual4<f64>;

/// The scalars [`Dynamics`] evaluates in: `f64` (values) and the dual numbers
/// [`Dual1`], [`Dual4`], [`Dual2`], so that a consumer can write one generic function
/// (an RK4 interval, a constraint) and get values and exact derivatives from it.
pub trait ModelScalar: Real {
    /// The model's state derivative and diagnostics in this scalar.
    fn evaluate(
        model: &dyn Dynamics,
        x: &[Self; 7],
        u: &[Self; 2],
    ) -> ([Self; 7], Diagnostics<Self>);
    /// The state derivative alone, bit for bit that of [`ModelScalar::evaluate`] (for
    /// callers that do not read the diagnostics: a model may then skip carrying their
    /// derivatives).
    fn state_derivative(model: &dyn Dynamics, x: &[Self; 7], u: &[Self; 2]) -> [Self; 7] {
        Self::evaluate(model, x, u).0
    }
}

impl ModelScalar for f64 {
    fn evaluate(model: &dyn Dynamics, x: &[f64; 7], u: &[f64; 2]) -> ([f64; 7], Diagnostics) {
        let (xd, d) = model.derivative(&State(SVector::from(*x)), &Control(SVector::from(*u)));
        (xd.0.into(), d)
    }
}

/// The dual scalars, each through its own [`Dynamics`] method.
macro_rules! model_scalar {
    ($($t:ty => $method:ident, $state_method:ident),*) => {$(
        impl ModelScalar for $t {
            fn evaluate(
                model: &dyn Dynamics,
                x: &[Self; 7],
                u: &[Self; 2],
            ) -> ([Self; 7], Diagnostics<Self>) {
                model.$method(x, u)
            }
            fn state_derivative(model: &dyn Dynamics, x: &[Self; 7], u: &[Self; 2]) -> [Self; 7] {
                model.$state_method(x, u)
            }
        }
    )*};
}

model_scalar!(
    Dual1 => derivative_dual, state_derivative_dual,
    Dual2 => derivative_dual2, state_derivative_dual2
);

impl ModelScalar for Dual4 {
    fn evaluate(
        model: &dyn Dynamics,
        x: &[Self; 7],
        u: &[Self; 2],
    ) -> ([Self; 7], Diagnostics<Self>) {
        model.derivative_dual4(x, u)
    }
}

/// Exact first derivatives of the model at one state and control.
#[derive(Debug, Clone, PartialEq)]
pub struct Jacobians {
    /// The state derivative.
    pub derivative: StateDerivative,
    /// The diagnostics.
    pub diagnostics: Diagnostics,
    /// `A = d xdot / d x` (7 x 7, states ordered as in [`State`]).
    pub a: SMatrix<f64, 7, 7>,
    /// `B = d xdot / d u` (7 x 2, controls ordered as in [`Control`]).
    pub b: SMatrix<f64, 7, 2>,
    /// The gradient of every diagnostic with respect to `(x, u)` (nine entries: the
    /// seven states, then the two controls).
    pub diagnostics_gradient: Diagnostics<SVector<f64, 9>>,
}

/// The model interface of trim, the optimiser and the simulator (each takes the
/// model through it, never through the vehicle's description).
///
/// Values come from [`Dynamics::derivative`]; exact derivatives from the same source
/// evaluated in dual numbers ([`Dynamics::derivative_dual`],
/// [`Dynamics::derivative_dual2`], and the Jacobians of [`Dynamics::jacobians`]).
pub trait Dynamics: Send + Sync + std::fmt::Debug {
    /// State derivative and diagnostics at a state and control.
    fn derivative(&self, x: &State, u: &Control) -> (StateDerivative, Diagnostics);
    /// [`Dynamics::derivative`] in first-order dual numbers: states and controls carry
    /// derivatives with respect to up to [`NDIR`] parameters of the caller, the result
    /// carries the exact derivatives of the state derivative and of every diagnostic.
    fn derivative_dual(&self, x: &[Dual1; 7], u: &[Dual1; 2]) -> ([Dual1; 7], Diagnostics<Dual1>);
    /// [`Dynamics::derivative`] in first-order dual numbers over four directions.
    fn derivative_dual4(&self, x: &[Dual4; 7], u: &[Dual4; 2]) -> ([Dual4; 7], Diagnostics<Dual4>);
    /// [`Dynamics::derivative`] in second-order dual numbers (gradients and Hessians
    /// with respect to up to [`NDIR2`] parameters of the caller).
    fn derivative_dual2(&self, x: &[Dual2; 7], u: &[Dual2; 2]) -> ([Dual2; 7], Diagnostics<Dual2>);
    /// The state derivative of [`Dynamics::derivative_dual`] alone, bit for bit (a model
    /// may skip carrying the diagnostics' derivatives; the shooting intervals of the
    /// transition read none).
    fn state_derivative_dual(&self, x: &[Dual1; 7], u: &[Dual1; 2]) -> [Dual1; 7] {
        self.derivative_dual(x, u).0
    }
    /// The state derivative of [`Dynamics::derivative_dual2`] alone, bit for bit.
    fn state_derivative_dual2(&self, x: &[Dual2; 7], u: &[Dual2; 2]) -> [Dual2; 7] {
        self.derivative_dual2(x, u).0
    }
    /// Exact `A = d xdot/dx`, `B = d xdot/du` and the diagnostics' gradients.
    fn jacobians(&self, x: &State, u: &Control) -> Jacobians {
        let xs: [Dual1; 7] = std::array::from_fn(|i| Dual1::from_re(x.0[i]).derivative(i));
        let us: [Dual1; 2] = std::array::from_fn(|i| Dual1::from_re(u.0[i]).derivative(7 + i));
        let (f, d) = self.derivative_dual(&xs, &us);
        let grad9 = |v: &Dual1| -> SVector<f64, 9> {
            let g = gradient(v);
            SVector::from_fn(|i, _| g[i])
        };
        let mut a = SMatrix::<f64, 7, 7>::zeros();
        let mut b = SMatrix::<f64, 7, 2>::zeros();
        for i in 0..7 {
            let g = grad9(&f[i]);
            for j in 0..7 {
                a[(i, j)] = g[j];
            }
            b[(i, 0)] = g[7];
            b[(i, 1)] = g[8];
        }
        Jacobians {
            derivative: StateDerivative(SVector::from_fn(|i, _| f[i].val())),
            diagnostics: d.map(|v| v.val()),
            a,
            b,
            diagnostics_gradient: d.map(grad9),
        }
    }
    /// The flight limits of Table 2 and the main-wing stall angles of Table 1 for the
    /// model's configuration.
    fn limits(&self) -> FlightLimits;
    /// Characteristic sizes solvers scale their equations with.
    fn scales(&self) -> ModelScales;
    /// The shaft speeds over which the propeller model holds, rad/s: the metamodel's
    /// training box (outside it the network is held flat), `None` for the direct BEMT
    /// (valid at every speed). Solvers bound the shaft speed to it.
    fn shaft_speed_range_rad_s(&self) -> Option<[f64; 2]>;
    /// Shaft speed of the unloaded motor at a throttle (motor voltage), rad/s: the
    /// upper bound of the shaft speed, used by solvers for first guesses.
    fn no_load_speed_rad_s(&self, throttle_v: f64) -> f64;
}

/// Limits of the flight (Table 1 and Table 2 of the paper), SI units except where
/// the name says deg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightLimits {
    /// Throttle range, V.
    pub throttle_v: [f64; 2],
    /// Elevator deflection range, deg.
    pub elevator_deg: [f64; 2],
    /// Horizontal-tail angle-of-attack range, deg.
    pub tail_alpha_deg: [f64; 2],
    /// Pitch-angle range, deg.
    pub pitch_deg: [f64; 2],
    /// Smallest rate of climb in transitions, m/s.
    pub min_climb_rate_m_s: f64,
    /// Main-wing stall angles (lower, upper) of the configuration, rad.
    pub wing_stall_rad: (f64, f64),
}

/// Characteristic sizes of a model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelScales {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Pitch moment of inertia, kg m^2.
    pub pitch_inertia_kg_m2: f64,
    /// Reference (main-wing) chord, m.
    pub chord_m: f64,
    /// Rotor (motor + propeller) inertia, kg m^2.
    pub rotor_inertia_kg_m2: f64,
}

/// Switches for parts of the model (for tests and studies; not in vehicle files).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelSwitches {
    /// Aerodynamic forces of wing, tail, fins, fuselage and gear (default on).
    pub aerodynamics: bool,
    /// Propeller forces and motor torque (default on).
    pub propulsion: bool,
}

impl Default for ModelSwitches {
    fn default() -> Self {
        ModelSwitches {
            aerodynamics: true,
            propulsion: true,
        }
    }
}

/// A model that counts its evaluations by kind (values, first-order duals over
/// [`NDIR`] and over four directions, second-order duals), otherwise the wrapped model
/// itself: for the measurements of where a solver's evaluations go (the trim grid's
/// `examples/grid_cost.rs`) and for tests that pin how many a solve takes.
#[derive(Debug)]
pub struct Counted<D: Dynamics> {
    inner: D,
    counts: [std::sync::atomic::AtomicUsize; 4],
}

impl<D: Dynamics> Counted<D> {
    /// Wraps a model, every count at zero.
    pub fn new(inner: D) -> Self {
        Counted {
            inner,
            counts: Default::default(),
        }
    }
    /// The wrapped model.
    pub fn inner(&self) -> &D {
        &self.inner
    }
    fn add(&self, k: usize) {
        self.counts[k].fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
    fn get(&self, k: usize) -> usize {
        self.counts[k].load(std::sync::atomic::Ordering::Relaxed)
    }
    /// Value evaluations ([`Dynamics::derivative`]).
    pub fn values(&self) -> usize {
        self.get(0)
    }
    /// First-order dual evaluations over [`NDIR`] directions (with or without the
    /// diagnostics, and through [`Dynamics::jacobians`]).
    pub fn duals(&self) -> usize {
        self.get(1)
    }
    /// First-order dual evaluations over four directions (the trim's Newton iteration).
    pub fn duals4(&self) -> usize {
        self.get(2)
    }
    /// Second-order dual evaluations (with or without the diagnostics).
    pub fn duals2(&self) -> usize {
        self.get(3)
    }
    /// Every count back to zero.
    pub fn reset(&self) {
        for c in &self.counts {
            c.store(0, std::sync::atomic::Ordering::Relaxed);
        }
    }
}

impl<D: Dynamics> Dynamics for Counted<D> {
    fn derivative(&self, x: &State, u: &Control) -> (StateDerivative, Diagnostics) {
        self.add(0);
        self.inner.derivative(x, u)
    }
    fn derivative_dual(&self, x: &[Dual1; 7], u: &[Dual1; 2]) -> ([Dual1; 7], Diagnostics<Dual1>) {
        self.add(1);
        self.inner.derivative_dual(x, u)
    }
    fn derivative_dual4(&self, x: &[Dual4; 7], u: &[Dual4; 2]) -> ([Dual4; 7], Diagnostics<Dual4>) {
        self.add(2);
        self.inner.derivative_dual4(x, u)
    }
    fn derivative_dual2(&self, x: &[Dual2; 7], u: &[Dual2; 2]) -> ([Dual2; 7], Diagnostics<Dual2>) {
        self.add(3);
        self.inner.derivative_dual2(x, u)
    }
    fn state_derivative_dual(&self, x: &[Dual1; 7], u: &[Dual1; 2]) -> [Dual1; 7] {
        self.add(1);
        self.inner.state_derivative_dual(x, u)
    }
    fn state_derivative_dual2(&self, x: &[Dual2; 7], u: &[Dual2; 2]) -> [Dual2; 7] {
        self.add(3);
        self.inner.state_derivative_dual2(x, u)
    }
    fn jacobians(&self, x: &State, u: &Control) -> Jacobians {
        self.add(1);
        self.inner.jacobians(x, u)
    }
    fn limits(&self) -> FlightLimits {
        self.inner.limits()
    }
    fn scales(&self) -> ModelScales {
        self.inner.scales()
    }
    fn shaft_speed_range_rad_s(&self) -> Option<[f64; 2]> {
        self.inner.shaft_speed_range_rad_s()
    }
    fn no_load_speed_rad_s(&self, throttle_v: f64) -> f64 {
        self.inner.no_load_speed_rad_s(throttle_v)
    }
}
