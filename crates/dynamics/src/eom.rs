//! The equations of motion (1)-(7) of the paper, with the virtual mass in (2) only:
//!
//! ```text
//! U'     = -Q W - g sin(theta) + X_a / m
//! W'     =  Q U + g cos(theta) + Z_a / (m + m_v)
//! theta' =  Q
//! Q'     =  M_a / J_Y
//! X'     =  U cos(theta) + W sin(theta)
//! H'     =  U sin(theta) - W cos(theta)
//! omega' = (T_m - Q_p) / J_pm
//! ```
use crate::model::{Diagnostics, Dual1, Dual2, Dual4, Dynamics, FlightLimits, ModelScales};
use crate::state::{Control, State, StateDerivative};
use crate::vehicle::Vehicle;
use nalgebra::SVector;
use tailsit_aero::Real;

impl Vehicle {
    /// The equations of motion in any scalar of the model (values, or dual numbers
    /// for exact derivatives): the state derivative `(U', W', theta', Q', X', H',
    /// omega')` and the diagnostics at states `x` and controls `u` (ordered as in
    /// [`State`] and [`Control`]).
    pub fn derivative_generic<T: Real>(&self, x: &[T; 7], u: &[T; 2]) -> ([T; 7], Diagnostics<T>) {
        let d = self.forces_generic(x, u);
        (self.eom(x, &eom_inputs(&d, |v| *v)), d)
    }

    /// Equations (1)-(7) given the forces and moments of the build-up: the five
    /// diagnostics of [`EomInputs`] (the forces, the pitching moment and the two
    /// torques), all the state-derivative-only duals carry (`eom_inputs`; the test
    /// `state_derivative_alone_equals_the_full_evaluation_bit_for_bit` compares them
    /// with the full evaluation).
    fn eom<T: Real>(&self, x: &[T; 7], d: &EomInputs<T>) -> [T; 7] {
        let s = &self.spec;
        let (m, g) = (s.mass.mass_kg, s.environment.g_m_s2);
        let (uu, ww, th, q) = (x[0], x[1], x[2], x[3]);
        let (st, ct) = th.sin_cos();
        [
            -(q * ww) - st * g + d.x_force_n / m,
            q * uu + ct * g + d.z_force_n / (m + self.virtual_mass_kg),
            q,
            d.pitch_moment_nm / s.mass.pitch_inertia_kg_m2,
            uu * ct + ww * st,
            uu * st - ww * ct,
            (d.motor_torque_nm - d.prop_torque_nm) / s.propulsion.motor.inertia_kg_m2,
        ]
    }

    /// [`Vehicle::derivative_generic`] in [`Dual1`], by the chain rule through the
    /// force build-up's six inputs (as [`Vehicle::derivative_dual2_lifted`], first
    /// order: `grad f = G g`).
    fn derivative_dual_lifted(
        &self,
        x: &[Dual1; 7],
        u: &[Dual1; 2],
    ) -> ([Dual1; 7], Diagnostics<Dual1>) {
        let (d6, lift) = self.build_up_six(x, u);
        let d = d6.map(|f| lift.first(f));
        (self.eom(x, &eom_inputs(&d, |v| *v)), d)
    }

    /// The force build-up in six-direction first-order duals at the real parts of `x`,
    /// `u`, and the chain rule that carries a result to the caller's directions.
    fn build_up_six(
        &self,
        x: &[Dual1; 7],
        u: &[Dual1; 2],
    ) -> (
        Diagnostics<tailsit_aero::dense_dual::DenseDual6<f64>>,
        Lift1,
    ) {
        use tailsit_aero::real::gradient;
        type D6 = tailsit_aero::dense_dual::DenseDual6<f64>;
        let z = build_up_inputs(x, u);
        let (x6, u6) = six_direction_inputs(x, u, |v, k| D6::from_re(v).derivative(k));
        let d6 = self.forces_generic(&x6, &u6);
        let mut gz = nalgebra::SMatrix::<f64, { crate::model::NDIR }, 6>::zeros();
        for (j, v) in z.iter().enumerate() {
            gz.set_column(j, &gradient(*v));
        }
        (d6, Lift1 { gz })
    }

    /// The state derivative alone of [`Vehicle::derivative_dual_lifted`], bit for bit
    /// (the diagnostics the equations of motion do not read are not carried to the
    /// caller's directions).
    pub(crate) fn state_derivative_dual_lifted(
        &self,
        x: &[Dual1; 7],
        u: &[Dual1; 2],
    ) -> [Dual1; 7] {
        let (d6, lift) = self.build_up_six(x, u);
        self.eom(x, &eom_inputs(&d6, |f| lift.first(f)))
    }

    /// [`Vehicle::derivative_generic`] in [`Dual2`], by the chain rule through the
    /// force build-up's own inputs.
    ///
    /// The forces and moments depend on six of the nine inputs only, `(U, W, Q, omega,
    /// delta_e, delta_thr)` (pitch attitude and position enter the equations of motion,
    /// not the build-up). The build-up is therefore evaluated once in a second-order
    /// dual over those six directions, and each result `f(z)` is carried to the
    /// caller's [`NDIR2`](crate::model::NDIR2) directions by the exact second-order chain
    /// rule, `grad f = G g`, `hess f = G H G' + sum_j g_j hess z_j`, with `G` the
    /// inputs' gradients, `g` and `H` the six-direction gradient and Hessian. Same
    /// numbers as evaluating the build-up in [`Dual2`] directly (to round-off: the
    /// test `lifted_derivatives_equal_direct_ones`), at a quarter of the cost (measured
    /// when [`Dual2`] carried twelve directions), since a six-direction dual carries 43
    /// numbers against 157 (111 for ten). Within the six, the propellers and the wing
    /// run in four directions and the tail, fins and fuselage in five
    /// ([`Vehicle::forces_six2`]: the same numbers, 27 % fewer instructions).
    fn derivative_dual2_lifted(
        &self,
        x: &[Dual2; 7],
        u: &[Dual2; 2],
    ) -> ([Dual2; 7], Diagnostics<Dual2>) {
        let (d6, lift) = self.build_up_six2(x, u);
        let d = d6.map(|f| lift.second(f));
        (self.eom(x, &eom_inputs(&d, |v| *v)), d)
    }

    /// The force build-up in six-direction second-order duals at the real parts of
    /// `x`, `u`, and the chain rule that carries a result to the caller's directions.
    fn build_up_six2(
        &self,
        x: &[Dual2; 7],
        u: &[Dual2; 2],
    ) -> (Diagnostics<num_dual::Dual2SVec64<6>>, Lift2) {
        type D6 = num_dual::Dual2SVec64<6>;
        const N: usize = crate::model::NDIR2;
        let z = build_up_inputs(x, u);
        let (x6, u6) = six_direction_inputs(x, u, |v, k| D6::from_re(v).derivative(k));
        let d6 = self.forces_six2(&x6, &u6);
        // the inputs' gradients (columns of G) and Hessians
        let mut gz = nalgebra::SMatrix::<f64, N, 6>::zeros();
        let mut hz: [Option<nalgebra::SMatrix<f64, N, N>>; 6] = [None; 6];
        for (j, v) in z.iter().enumerate() {
            if let Some(m) = &v.v1.0 {
                gz.set_column(
                    j,
                    &nalgebra::SVector::<f64, N>::from_column_slice(m.as_slice()),
                );
            }
            if let Some(m) = &v.v2.0 {
                hz[j] = Some(nalgebra::SMatrix::from_column_slice(m.as_slice()));
            }
        }
        (d6, Lift2 { gz, hz })
    }

    /// The state derivative alone of [`Vehicle::derivative_dual2_lifted`], bit for bit
    /// (the diagnostics the equations of motion do not read are not carried to the
    /// caller's directions: 5 of the 24 lifts).
    pub(crate) fn state_derivative_dual2_lifted(
        &self,
        x: &[Dual2; 7],
        u: &[Dual2; 2],
    ) -> [Dual2; 7] {
        let (d6, lift) = self.build_up_six2(x, u);
        self.eom(x, &eom_inputs(&d6, |f| lift.second(f)))
    }
}

/// The diagnostics [`Vehicle::eom`] reads (the rest it does not need to see: a
/// whole `Diagnostics` of twelve-direction duals is 2.5 KB to build).
struct EomInputs<T> {
    x_force_n: T,
    z_force_n: T,
    pitch_moment_nm: T,
    motor_torque_nm: T,
    prop_torque_nm: T,
}

/// The diagnostics [`Vehicle::eom`] reads, carried by `lift`.
fn eom_inputs<D: Real, T: Real>(d: &Diagnostics<D>, lift: impl Fn(&D) -> T) -> EomInputs<T> {
    EomInputs {
        x_force_n: lift(&d.x_force_n),
        z_force_n: lift(&d.z_force_n),
        pitch_moment_nm: lift(&d.pitch_moment_nm),
        motor_torque_nm: lift(&d.motor_torque_nm),
        prop_torque_nm: lift(&d.prop_torque_nm),
    }
}

/// The first-order chain rule from the build-up's six inputs to the caller's
/// directions: `grad f = G g`.
struct Lift1 {
    gz: nalgebra::SMatrix<f64, { crate::model::NDIR }, 6>,
}

impl Lift1 {
    fn first(&self, f: &tailsit_aero::dense_dual::DenseDual6<f64>) -> Dual1 {
        use tailsit_aero::real::gradient;
        let g = gradient(f);
        if g.iter().all(|v| *v == 0.0) {
            return Dual1::from_re(f.re);
        }
        Dual1::with_gradient(f.re, (self.gz * g).into())
    }
}

/// The second-order chain rule: `grad f = G g`, `hess f = G H G' + sum_j g_j hess z_j`.
struct Lift2 {
    gz: nalgebra::SMatrix<f64, { crate::model::NDIR2 }, 6>,
    hz: [Option<nalgebra::SMatrix<f64, { crate::model::NDIR2 }, { crate::model::NDIR2 }>>; 6],
}

impl Lift2 {
    fn second(&self, f: &num_dual::Dual2SVec64<6>) -> Dual2 {
        use tailsit_aero::real::gradient_hessian;
        if f.v1.0.is_none() && f.v2.0.is_none() {
            return Dual2::from_re(f.re);
        }
        let (g, h) = gradient_hessian(f);
        let v1 = self.gz * g;
        let gh = self.gz * h;
        let mut v2 = gh * self.gz.transpose();
        for (j, hj) in self.hz.iter().enumerate() {
            if let Some(hj) = hj {
                if g[j] != 0.0 {
                    v2 += hj * g[j];
                }
            }
        }
        Dual2::new(
            f.re,
            num_dual::Derivative::some(num_dual_na::SMatrix::from_column_slice(v1.as_slice())),
            num_dual::Derivative::some(num_dual_na::SMatrix::from_column_slice(v2.as_slice())),
        )
    }
}

/// Where the force build-up's six inputs `(U, W, Q, omega, delta_e, delta_thr)` sit
/// among the states: the directions 0..4 of the six-direction lift (the two controls
/// are 4 and 5). Pitch attitude and position enter only the equations of motion.
const BUILD_UP_DIRECTION: [Option<usize>; 7] =
    [Some(0), Some(1), None, Some(2), None, None, Some(3)];

/// The build-up's six inputs among `x` and `u`, in the lift's direction order.
fn build_up_inputs<'a, T>(x: &'a [T; 7], u: &'a [T; 2]) -> [&'a T; 6] {
    [&x[0], &x[1], &x[3], &x[6], &u[0], &u[1]]
}

/// The states and controls at the real parts of `x`, `u` in a six-direction dual,
/// seeded by `seed(value, direction)` on the build-up's inputs (the other states are
/// constants).
fn six_direction_inputs<T: Real, D: Real>(
    x: &[T; 7],
    u: &[T; 2],
    seed: impl Fn(f64, usize) -> D,
) -> ([D; 7], [D; 2]) {
    let xs = std::array::from_fn(|i| match BUILD_UP_DIRECTION[i] {
        Some(k) => seed(x[i].val(), k),
        None => D::cst(x[i].val()),
    });
    (xs, [seed(u[0].val(), 4), seed(u[1].val(), 5)])
}

impl Dynamics for Vehicle {
    fn derivative(&self, x: &State, u: &Control) -> (StateDerivative, Diagnostics) {
        let (xd, d) = self.derivative_generic::<f64>(&x.0.into(), &u.0.into());
        (StateDerivative(SVector::from(xd)), d)
    }

    fn derivative_dual(&self, x: &[Dual1; 7], u: &[Dual1; 2]) -> ([Dual1; 7], Diagnostics<Dual1>) {
        self.derivative_dual_lifted(x, u)
    }

    fn derivative_dual4(&self, x: &[Dual4; 7], u: &[Dual4; 2]) -> ([Dual4; 7], Diagnostics<Dual4>) {
        self.derivative_generic(x, u)
    }

    fn derivative_dual2(&self, x: &[Dual2; 7], u: &[Dual2; 2]) -> ([Dual2; 7], Diagnostics<Dual2>) {
        self.derivative_dual2_lifted(x, u)
    }

    fn state_derivative_dual(&self, x: &[Dual1; 7], u: &[Dual1; 2]) -> [Dual1; 7] {
        self.state_derivative_dual_lifted(x, u)
    }

    fn state_derivative_dual2(&self, x: &[Dual2; 7], u: &[Dual2; 2]) -> [Dual2; 7] {
        self.state_derivative_dual2_lifted(x, u)
    }

    fn limits(&self) -> FlightLimits {
        let l = &self.spec.limits;
        FlightLimits {
            throttle_v: l.throttle_v,
            elevator_deg: self.spec.tail.elevator_limits_deg,
            tail_alpha_deg: l.tail_alpha_deg,
            pitch_deg: l.pitch_deg,
            min_climb_rate_m_s: l.min_climb_rate_m_s,
            wing_stall_rad: self.wing_stall_rad(),
        }
    }

    fn scales(&self) -> ModelScales {
        let s = &self.spec;
        ModelScales {
            mass_kg: s.mass.mass_kg,
            pitch_inertia_kg_m2: s.mass.pitch_inertia_kg_m2,
            chord_m: s.wing.chord_m,
            rotor_inertia_kg_m2: s.propulsion.motor.inertia_kg_m2,
        }
    }

    fn shaft_speed_range_rad_s(&self) -> Option<[f64; 2]> {
        self.metamodel().map(|m| m.settings().omega_rad_s)
    }

    fn no_load_speed_rad_s(&self, throttle_v: f64) -> f64 {
        self.spec.propulsion.motor.no_load_speed_rad_s(throttle_v)
    }
}
