//! The force and moment build-up (Sections III.B to III.G of the paper).
//!
//! Body axes: `x` forward along the thrust line, `z` down, pitch nose-up positive.
//! Each surface sees the local velocity `(U + Q z, W - Q x)` at its quarter chord.
//!
//! 1. Each propeller gets `U_p = U + Q z_p`, `W_p = W - Q x_p` and returns thrust,
//!    torque, in-plane force H and induced velocity `v0` (direct BEMT or metamodel).
//!    With `propulsion.slipstream = "skewed"` the tube is carried by the crossflow
//!    ([`tailsit_aero::slipstream::crossflow_offset_m`]) and the immersed width is the
//!    chord of the tube's circle at the surface's height; the paper's tube (the
//!    default) goes straight aft along the shaft.
//! 2. Main wing and 4. horizontal tail: one lifting-surface function
//!    ([`Vehicle::forces`] calls it twice): behind each propeller the slipstream at
//!    the quarter chord, `s = x_p - x`, has growth factor `k_s` and diameter `d_s`; the
//!    immersed width is `d_s` (clipped to the span, overlaps shared). Free portions
//!    see the free stream, immersed portions `(U + Q z + k_s v0, W - Q x)`. Angles of
//!    attack add the incidence; on the tail the incidence is reduced by the downwash
//!    and the elevator adds a plain-flap lift, drag and moment increment
//!    ([`tailsit_aero::wing::control_increment`]: thin-airfoil effectiveness with a
//!    deflection-dependent efficiency); the tail's angle of attack, the one Table 2
//!    limits, is the geometric one.
//! 3. Downwash on the tail, equation (9): `eps = sum(S q C_L/(pi AR)) / sum(S q)`
//!    over the immersed and free wing portions.
//! 5. Fins (one behind each propeller, immersed): drag `q S_f c_d0`.
//! 6. Fuselage drag `C_Df(alpha)` on the frontal area (0.1 at 0/180 deg, 1.0 at 90 deg,
//!    shaped like the NACA 0012 drag between 0 and 90 deg and mirrored), slender-body
//!    moment (10) `M = 0.5 rho V^2 V_fus sin 2 alpha`; gear drag `q S_w C_Dg` through the CG.
//!
//! Rule for the per-propeller working arrays sized to the vehicle's propellers
//! (written before it was measured; seen before, in an exploration that set
//! [`MAX_PROPELLERS`] to the reference's 2: the state derivative's value 6 % and its
//! four-direction evaluation 8 % faster, the Hessians 2 %): the build-up's arrays of
//! [`MAX_PROPELLERS`] (16) scalars each, built and copied whole on every evaluation
//! (the propellers' outputs, the slipstream widths, induced velocities, immersed
//! areas and intervals; ~220 scalars, for a dual number of four directions ~10 KB),
//! become `arrayvec::ArrayVec`s holding one entry per propeller. The arithmetic is
//! the same, in the same order. Adopted if (a) the state derivative's values and
//! four-direction derivatives have the same bits as today's at 2 000 random states
//! of each reference configuration (a hash, compared before and after), (b)
//! criterion, alternated, each side's median over four rounds:
//! `derivative_value_metamodel` and `derivative_dual4_metamodel` each at least 4 %
//! faster, (c) the workspace's tests pass unchanged (the many-propeller test
//! included).
//!
//! Measured (session 19): **not adopted**. (a) held (the same hash), but (b) failed:
//! medians over four alternated rounds, the value 910 -> 922 ns (+1.3 %), four
//! directions 2.84 -> 2.75 us (-3.1 %): the vectors' length checks on every push and
//! index cost what the smaller copies save. (The exploration's 6 / 8 % came from
//! arrays of 2, which a vehicle file of up to 16 propellers cannot have.)
//!
//! Rule for a second variant (written before it was measured): the build-up is
//! generic over its arrays' capacity, compiled for 4 and for [`MAX_PROPELLERS`], and
//! a vehicle of up to 4 propellers (the reference has 2) takes the small copy; plain
//! arrays, no length checks. Adopted on the same (a), (b) and (c).
//!
//! Measured (session 19): **not adopted**. (a) held (the same hash); (b) medians over
//! four alternated rounds: four directions 2.89 -> 2.63 us (-9.2 %), but the value
//! 927 -> 905 ns (-2.4 %, the rule asks 4 % of both): an array of `f64` is cheap to
//! build whatever its length, so the gain is the dual numbers'.
//!
//! Adopted (session 24) together with the four-direction dual whose derivative part
//! is always stored, by the rule at `tailsit_aero::dense_dual` (a dense dual makes the
//! zeroing of a 16-entry array cost what an optional part did not): the build-up is
//! compiled for capacity 4 (`SMALL_CAPACITY`) and for [`MAX_PROPELLERS`].
use crate::model::Diagnostics;
use crate::spec::MAX_PROPELLERS;
use crate::state::{Control, State};
use crate::vehicle::Vehicle;
use num_dual::{Derivative, Dual2SVec64};
use num_dual_na::SMatrix;
use std::f64::consts::PI;
use tailsit_aero::motor::MotorOutput;
use tailsit_aero::propeller::PropellerOutput;
use tailsit_aero::slipstream::{
    crossflow_offset_m, immersed_span_fraction, slipstream, SlipstreamPath,
};
use tailsit_aero::wing::{ControlSurface, WingCurves};
use tailsit_aero::Real;

/// The capacity of the build-up's small copy (see the rule at
/// `tailsit_aero::dense_dual`): vehicles of up to this many propellers.
const SMALL_CAPACITY: usize = 4;

/// Where a lifting surface sits and how it is set (body axes from the CG).
struct SurfaceGeometry<T> {
    x_m: f64,
    z_m: f64,
    span_m: f64,
    chord_m: f64,
    area_m2: f64,
    incidence_rad: T,
    /// A plain control surface: (its constants, deflection in rad); the elevator on
    /// the tail, `None` on the wing.
    control: Option<(ControlSurface, T)>,
}

/// What one lifting surface returns besides its forces.
struct SurfaceLoads<T> {
    immersed_area_m2: T,
    /// Sums over the immersed portions of area x angle of attack, dynamic pressure, speed.
    alpha_area_sum: T,
    q_area_sum: T,
    speed_area_sum: T,
    /// Equation (9) sums over all portions: `S q C_L / (pi AR)` and `S q`.
    sq_eps: T,
    sq: T,
    alpha_free_rad: T,
    q_free_pa: T,
}

/// Force and moment totals (X_a, Z_a, M_a) being accumulated.
type Totals<'a, T> = (&'a mut T, &'a mut T, &'a mut T);

/// `z`'s value and its derivatives along the first `M` of its six directions (`z`
/// carries none along the others).
fn restrict<const M: usize>(z: &Dual2SVec64<6>) -> Dual2SVec64<M> {
    debug_assert!(z.v1.0.is_none_or(|g| g.iter().skip(M).all(|v| *v == 0.0)));
    Dual2SVec64::new(
        z.re,
        Derivative(z.v1.0.map(|g| SMatrix::from_fn(|_, j| g[j]))),
        Derivative(z.v2.0.map(|h| SMatrix::from_fn(|i, j| h[(i, j)]))),
    )
}

/// An `N`-direction second-order dual as an `M`-direction one (`M >= N`), zero along
/// the last `M - N`.
fn embed<const N: usize, const M: usize>(z: &Dual2SVec64<N>) -> Dual2SVec64<M> {
    let at = |i: usize, j: usize, h: &SMatrix<f64, N, N>| {
        if i < N && j < N {
            h[(i, j)]
        } else {
            0.0
        }
    };
    Dual2SVec64::new(
        z.re,
        Derivative(
            z.v1.0
                .map(|g| SMatrix::from_fn(|_, j| if j < N { g[j] } else { 0.0 })),
        ),
        Derivative(z.v2.0.map(|h| SMatrix::from_fn(|i, j| at(i, j, &h)))),
    )
}

/// What the force build-up's first part ([`Vehicle::forces_front`]: propellers, wing,
/// downwash) hands to the rest ([`Vehicle::forces_back`]).
#[derive(Clone, Copy)]
struct Front<T, const C: usize> {
    /// The diagnostics filled so far.
    d: Diagnostics<T>,
    props: [PropellerOutput<T>; C],
    /// X_a, Z_a, M_a so far.
    totals: (T, T, T),
    downwash_rad: T,
    qbar: T,
    /// Whether the aerodynamic forces follow (the model's switch).
    aerodynamics: bool,
}

impl<T: Copy, const C: usize> Front<T, C> {
    /// Each number mapped by `f`.
    fn map<U: Copy>(&self, f: impl Fn(&T) -> U) -> Front<U, C> {
        Front {
            d: self.d.map(&f),
            props: self.props.map(|p| PropellerOutput {
                thrust_n: f(&p.thrust_n),
                torque_nm: f(&p.torque_nm),
                inplane_force_n: f(&p.inplane_force_n),
                induced_velocity_m_s: f(&p.induced_velocity_m_s),
            }),
            totals: (f(&self.totals.0), f(&self.totals.1), f(&self.totals.2)),
            downwash_rad: f(&self.downwash_rad),
            qbar: f(&self.qbar),
            aerodynamics: self.aerodynamics,
        }
    }
}

impl Vehicle {
    /// Forces, moments and diagnostics at a state and control.
    pub fn forces(&self, x: &State, ctl: &Control) -> Diagnostics {
        let xs: [f64; 7] = x.0.into();
        let us: [f64; 2] = ctl.0.into();
        self.forces_generic(&xs, &us)
    }

    /// [`Vehicle::forces`] in any scalar of the model: states `(U, W, theta, Q, X, H,
    /// omega)` and controls `(delta_e, throttle)` as in [`State`] and [`Control`].
    pub fn forces_generic<T: Real>(&self, x: &[T; 7], ctl: &[T; 2]) -> Diagnostics<T> {
        if self.spec.propulsion.mounts.len() <= SMALL_CAPACITY {
            self.forces_sized::<T, SMALL_CAPACITY>(x, ctl)
        } else {
            self.forces_sized::<T, MAX_PROPELLERS>(x, ctl)
        }
    }

    /// [`Vehicle::forces_generic`] with per-propeller working arrays of capacity `C`
    /// (at least the vehicle's propellers).
    //
    // Rule for the propellers and the wing in four directions (issue 15, session 38;
    // written before it is built or measured). Seen before: an RK4 stage's
    // second-order state derivative (`state_derivative_hessians_stage_metamodel`)
    // took 21.6..23.5 us in session 38 whether `Dual2` carried twelve directions or
    // ten: the force build-up in six-direction second-order duals (43 numbers a
    // number) is most of it, and seven of an element's eight model evaluations are
    // such stages. The propellers, the wing (immersed and free portions) and the
    // downwash read four of the six inputs, (U, W, Q, omega); the elevator enters the
    // tail alone and the throttle the motor alone. The change: for the second-order
    // six-direction build-up only (`Vehicle::build_up_six2`), the propellers, the wing
    // and the downwash are evaluated in four-direction second-order duals (21 numbers)
    // and their results embedded in six directions (the elevator's and throttle's
    // entries zero), the tail, fins, fuselage and motor following in six, in today's
    // order of operations; every other scalar runs the same code as one piece. As
    // num-dual's arithmetic is entry by entry, every number is then the same but for
    // the sign of a zero. Adopted if (1) `examples/model_hash.rs` (second-order duals
    // hashed as numbers with unsigned zeros) gives today's eight hashes, and
    // `crates/transition/examples/hessian_bits.rs` today's five; the five single-start
    // paper cases end with today's iterations and objectives; the workspace's tests
    // pass; (2) criterion, old and new builds alternated, two runs each: the median of
    // `state_derivative_hessians_stage_metamodel` at least 15 % below the old's in
    // both pairs; the five single-start cases on one thread over three alternated
    // rounds: the median summed Hessian time at least 8 % below the old's and the
    // median summed wall time lower; (3) the README's test command passes.
    //
    // Measured (session 38): **not adopted**, by (2)'s criterion clause. (1) held: the
    // eight model hashes and the five cases' element-Hessian hashes unchanged (and
    // with the build-up only split in two, before the four-direction part, the
    // hashes of every value, Jacobian and dual unchanged too). (2) criterion
    // `state_derivative_hessians_stage_metamodel`, new / old alternated: 36.3 / 42.3
    // us (-14.1 %), 32.3 / 35.4 us (-8.9 %), the rule asks 15 % in both, in a noisy
    // phase of the machine (the old build's figure was 22.1..23.5 us an hour before);
    // the five single-start cases, three alternated rounds, old / new: Hessian time
    // 5.172 / 5.303 / 5.269 s against 4.798 / 4.672 / 4.839 s (median -8.9 %), wall
    // 15.09 / 15.56 / 15.41 s against 15.30 / 15.27 / 15.46 s (median -0.7 %). The
    // code as measured is in f0cc219 (`forces_front`, `forces_back`, `forces_six2`).
    //
    // Rule for a second variant (session 38, written after the first's measurement,
    // before this one is built): the propellers, wing and downwash in four directions
    // as above, then the tail, fins and fuselage, which read the elevator but not the
    // throttle, in five (31 numbers a number), and only the motor and the totals in
    // six; today's order of operations, so the same numbers but for the sign of a
    // zero. Judged by instruction counts, which the machine's phase does not move (the
    // first variant's criterion pairs varied by 9..14 %). Adopted if (1) as the first
    // variant's (1); (2) callgrind on `examples/eval_loop.rs` (`MODE=dual2`, the
    // difference of N = 2 000 and N = 1 000): instructions per second-order state
    // derivative at least 25 % below the old build's; the five single-start cases on
    // one thread over three alternated rounds: the median summed Hessian time at least
    // 8 % below the old's and the median summed wall time lower; (3) the README's test
    // command passes.
    //
    // Measured (session 38): **adopted**: (3) passed (the fresh-clone CI on 3f90a3c,
    // 1 318 s). (1)
    // the eight model hashes and the five cases' element-Hessian hashes unchanged; the
    // five cases' iterations and objectives as before (25 / 103 / 81 / 166 / 93;
    // 1.74910, 2.33297, 7.90553, 1.72418, 1.96580); the dynamics', trim's and
    // transition's tests pass, and a test compares the split build-up with the whole
    // one entry by entry (`the_split_second_order_build_up_gives_the_whole_ones_numbers`,
    // which fails if the elevator's derivatives are dropped). (2) callgrind: 279 515
    // -> 204 658 instructions per second-order state derivative (-26.8 %); three
    // alternated rounds of the five cases, old / new: Hessian time 5.492 / 5.375 /
    // 4.942 s against 4.435 / 4.292 / 4.749 s (median -17.5 %), wall 16.37 / 16.61 /
    // 14.88 s against 15.14 / 14.66 / 16.78 s (median -7.5 %).
    //
    // Rule for moving less (session 38, written before it is built): callgrind shows
    // `memcpy` at 29.5 % of the split build-up's instructions, 31 300 an evaluation
    // from `forces_six2_sized` alone (about 40 copies of a `Front`, 10..12 KB each, at
    // the parts' boundaries). The change: the rear updates its `Front` in place (by
    // `&mut`), the finish takes the diagnostics out of it; the same operations on the
    // same numbers in the same order. Adopted if the eight model hashes and the five
    // element-Hessian hashes are unchanged and callgrind's instructions per
    // second-order state derivative (as above) fall by at least 3 %.
    //
    // Measured (session 38): **not adopted**: the hashes unchanged, but 204 658 ->
    // 202 579 instructions (-1.0 %); the copies are elsewhere (the parts' maps from
    // one dual to the next, the lifting surfaces' results).
    //
    // Rule for the trim's four-direction build-up split the same way (issue 14,
    // session 39; written before it is built or measured). Seen before: one trim
    // point is ~88 700 instructions, ~67 000 of them its four four-direction model
    // evaluations (session 27's callgrind); the trim seeds its unknowns (alpha, or
    // theta in hover; omega; elevator; throttle) as the four directions in that
    // order, so the build-up's state inputs (U, W, Q, omega) carry the first two
    // directions only and the elevator the first three. The change: `Dual4`'s
    // evaluation checks that pattern at run time and, where it holds, evaluates the
    // propellers, wing and downwash in two-direction duals, the tail, fins and
    // fuselage in three, the motor and the totals in four, each result embedded in
    // the next (today's order of operations); any other seeding runs the whole
    // build-up as today. Adopted if (1) the eight model hashes
    // (`examples/model_hash.rs`) are today's; `examples/dual4_dump.rs` with the
    // trim's seeding pattern gives today's numbers but for the sign of a zero; the
    // eight default trim grids (both model sets, `crates/trim/examples/grid_cost.rs`
    // with `DUMP`) give every point's status and unknowns bit for bit, with today's
    // evaluation counts; a test compares the split evaluation with the whole one
    // entry by entry; the workspace's tests pass; (2) callgrind on
    // `examples/eval_loop.rs` with the trim's seeding (`MODE=dual4trim`, the
    // difference of N = 2 000 and N = 1 000): instructions per four-direction state
    // derivative at least 10 % below the old build's; criterion, old and new builds
    // alternated three times (`cargo bench -p tailsit-trim`): the medians of
    // `trim_grid_default_all_four` and of `trim_point_v12_level` lower in at
    // least two of the three pairs; (3) the README's test command passes.
    //
    // Measured (session 39): **not adopted**, by (2)'s criterion clause. (1) held: the
    // eight model hashes unchanged; `dual4_dump` with `SEED=trim` the same numbers
    // (2 496 of 16 000 lines differ, in 7 084 signs of zeros only); the eight default
    // grids' dumps identical byte for byte, with the same evaluation counts; a test
    // compared the split with the whole build-up entry by entry (both model sets, four
    // configurations, six states) and failed when the elevator's derivatives were
    // dropped. (2) callgrind: 17 587 -> 15 492 instructions per four-direction state
    // derivative at the trim's seeding (-11.9 %, the rule asks 10 %); criterion, old /
    // new in three alternated pairs: `trim_point_v12_level` 10.34 / 8.45, 7.75 / 10.04,
    // 7.85 / 7.77 us (lower in two pairs), but `trim_grid_default_all_four` 418.2 /
    // 364.5, 363.5 / 363.8, 312.3 / 366.0 ms (lower in one: the rule asks two). The
    // machine's phase moved the old build's grid by 1.34 x within the three pairs.
    // The code as measured is in 4a8a3db (`forces_dual4`, `DenseDual2`, `DenseDual3`).
    fn forces_sized<T: Real, const C: usize>(&self, x: &[T; 7], ctl: &[T; 2]) -> Diagnostics<T> {
        let front = self.forces_front::<T, C>(x);
        self.forces_finish(self.forces_rear(front, x, ctl[0]), x, ctl)
    }

    /// [`Vehicle::forces_generic`] in six-direction second-order duals whose states
    /// carry derivatives in the first four directions only (the force build-up's
    /// inputs U, W, Q, omega; the elevator in the fifth, the throttle in the sixth):
    /// the propellers, wing and downwash ([`Vehicle::forces_front`], which read no
    /// control) in four-direction duals (21 numbers a number against 43), the tail,
    /// fins and fuselage ([`Vehicle::forces_rear`], which read the elevator) in five
    /// (31), each result embedded in the next; the motor and the totals in six. The
    /// same numbers as [`Vehicle::forces_generic`] in six directions but for the sign of
    /// a zero (num-dual's arithmetic is entry by entry; the rule above).
    pub(crate) fn forces_six2(
        &self,
        x: &[Dual2SVec64<6>; 7],
        ctl: &[Dual2SVec64<6>; 2],
    ) -> Diagnostics<Dual2SVec64<6>> {
        if self.spec.propulsion.mounts.len() <= SMALL_CAPACITY {
            self.forces_six2_sized::<SMALL_CAPACITY>(x, ctl)
        } else {
            self.forces_six2_sized::<MAX_PROPELLERS>(x, ctl)
        }
    }

    fn forces_six2_sized<const C: usize>(
        &self,
        x: &[Dual2SVec64<6>; 7],
        ctl: &[Dual2SVec64<6>; 2],
    ) -> Diagnostics<Dual2SVec64<6>> {
        let x4: [Dual2SVec64<4>; 7] = std::array::from_fn(|i| restrict(&x[i]));
        let front = self.forces_front::<_, C>(&x4).map(embed::<4, 5>);
        let x5: [Dual2SVec64<5>; 7] = std::array::from_fn(|i| restrict(&x[i]));
        let rear = self.forces_rear(front, &x5, restrict(&ctl[0]));
        self.forces_finish(rear.map(embed::<5, 6>), x, ctl)
    }

    /// The force build-up's first part, which reads the states `(U, W, Q, omega)`
    /// only: the propellers, the wing (its immersed and free portions) and the
    /// downwash, with the diagnostics they give and the totals so far.
    fn forces_front<T: Real, const C: usize>(&self, x: &[T; 7]) -> Front<T, C> {
        let s = &self.spec;
        let rho = s.environment.rho_kg_m3;
        let (u, w, q) = (x[0], x[1], x[3]);
        let omega = x[6];
        let v2 = u * u + w * w;
        let (airspeed, alpha) = speed_and_angle(u, w, v2);
        let qbar = v2 * (0.5 * rho);
        let mut d = Diagnostics::zeroed();
        d.airspeed_m_s = airspeed;
        d.alpha_rad = alpha;
        d.q_free_pa = qbar;
        let zero = T::cst(0.0);
        let (mut fx, mut fz, mut m) = (zero, zero, zero);
        let n_p = s.propulsion.mounts.len();

        // 1. propellers
        let none = PropellerOutput {
            thrust_n: zero,
            torque_nm: zero,
            inplane_force_n: zero,
            induced_velocity_m_s: zero,
        };
        let mut props = [none; C];
        let mut prop_q_sum = zero;
        // Rule for an elevator model range (issue 14, session 21), written before it was
        // run: a state whose elevator exceeds 90 deg would be outside the model's range
        // (`in_model_range` false, as outside the propeller metamodel's box), a flap
        // turned further facing the flow with its other side, which the plain-flap model
        // (thin-airfoil effectiveness, an efficiency fit to readings up to 40 deg, the
        // `sin^2` profile drag) does not describe; the trim's out-of-range rule (two
        // iterates in a row outside) would then end such solves. Seen before: a trim
        // solve of the validated clean grid that ends at the iteration limit (63
        // evaluations) crawls with its elevator at 82..100 deg, each step capped at 0.3
        // rad, the plain-flap lift increment flat in the deflection there (`eta delta`
        // saturates); on the eight default grids 21..93 converged trims per grid have
        // their elevator beyond 60 deg (all infeasible: the limit is 30 deg), and
        // 94..711 failed points end beyond it. Adopted if (a) on the eight default grids
        // the feasible points are the same, and every point converged before with its
        // elevator within the range converges, every unknown within 1e-6 (rad, rad/s /
        // 1000, rad, V / 10); (b) the coverage, continuation, trim-findings and
        // transition-findings tests pass unchanged; (c) the weighted evaluations of the
        // eight grids (a dual counted as 2.6 values) fall by at least 4 %; (d) the
        // criterion median of `trim_grid_default_all_four` is lower than today's over
        // four runs of each build, alternated.
        //
        // Measured (`examples/grid_cost.rs`, session 21): **not adopted**, by (a) and
        // (c). The weighted evaluations fall by 2.25 % only (1 467 410 -> 1 434 333; 6.2
        // % on the clean paper grid, 0.8..2.0 % on the validated ones); the paper grids
        // keep every feasible point and lose 25..80 converged ones (their elevators
        // beyond 90 deg, as the rule allows), but the validated clean grid loses two
        // feasible points and one envelope edge, and points of three validated grids
        // move to other roots (up to 5.8 scaled units) where a march's path changed.
        for (i, mt) in s.propulsion.mounts.iter().enumerate().take(C) {
            let up = u + q * mt.z_m;
            let wp = w - q * mt.x_m;
            let (o, ok) = if i > 0
                && mt.x_m == s.propulsion.mounts[0].x_m
                && mt.z_m == s.propulsion.mounts[0].z_m
            {
                (props[0], d.in_model_range)
            } else {
                self.propeller_forces(omega, up, wp)
            };
            d.in_model_range &= ok;
            props[i] = o;
            fx += o.thrust_n;
            fz -= o.inplane_force_n;
            m += o.thrust_n * mt.z_m + o.inplane_force_n * mt.x_m;
            prop_q_sum += o.torque_nm;
            d.roll_torque_reaction_nm += o.torque_nm * mt.spin;
        }
        let inv_np = 1.0 / n_p as f64;
        let mean = |f: fn(&PropellerOutput<T>) -> T| {
            props.iter().take(n_p).map(f).fold(zero, |a, b| a + b) * inv_np
        };
        d.thrust_n = mean(|p| p.thrust_n);
        d.inplane_force_n = mean(|p| p.inplane_force_n);
        d.induced_velocity_m_s = mean(|p| p.induced_velocity_m_s);
        d.prop_torque_nm = prop_q_sum * inv_np;

        if !self.switches.aerodynamics {
            return Front {
                d,
                props,
                totals: (fx, fz, m),
                downwash_rad: zero,
                qbar,
                aerodynamics: false,
            };
        }

        // 2. main wing, split into the portions immersed in each slipstream and the free rest
        let wg = &s.wing;
        let wing = self.lifting_surface(
            &self.wing,
            &SurfaceGeometry {
                x_m: wg.x_m,
                z_m: wg.z_m,
                span_m: wg.span_m,
                chord_m: wg.chord_m,
                area_m2: self.wing_area_m2,
                incidence_rad: T::cst(wg.incidence_deg.to_radians()),
                control: None,
            },
            (u, w, q),
            &props,
            (&mut fx, &mut fz, &mut m),
        );
        let s_im_total = wing.immersed_area_m2;
        let has_im = s_im_total.val() > 0.0;
        let af = wing.alpha_free_rad;
        let (sq_eps, sq) = (wing.sq_eps, wing.sq);
        d.alpha_wing_free_rad = af;
        d.alpha_wing_immersed_rad = if has_im {
            immersed_angle(
                wing.alpha_area_sum.div_r(s_im_total),
                af,
                s_im_total / self.wing_area_m2,
            )
        } else {
            af
        };
        d.q_immersed_pa = if has_im {
            wing.q_area_sum.div_r(s_im_total)
        } else {
            wing.q_free_pa
        };
        let (ul, wl) = (u + q * wg.z_m, w - q * wg.x_m);
        d.slipstream_speed_m_s = if has_im {
            wing.speed_area_sum.div_r(s_im_total)
        } else {
            ul.hypot_r(wl)
        };
        d.immersed_fraction = s_im_total / self.wing_area_m2;

        // 3. downwash, equation (9)
        let eps = if sq.val() > 1e-12 {
            sq_eps.div_r(sq)
        } else {
            zero
        };
        d.downwash_rad = eps;
        Front {
            d,
            props,
            totals: (fx, fz, m),
            downwash_rad: eps,
            qbar,
            aerodynamics: true,
        }
    }

    /// The force build-up's second part, after [`Vehicle::forces_front`]: the tail
    /// (with the elevator `elevator_rad`), the fins, the fuselage and gear.
    fn forces_rear<T: Real, const C: usize>(
        &self,
        front: Front<T, C>,
        x: &[T; 7],
        elevator_rad: T,
    ) -> Front<T, C> {
        if !front.aerodynamics {
            return front;
        }
        let s = &self.spec;
        let rho = s.environment.rho_kg_m3;
        let (u, w, q) = (x[0], x[1], x[3]);
        let zero = T::cst(0.0);
        let radius = self.propeller.radius_m();
        let n_p = s.propulsion.mounts.len();
        let Front {
            mut d,
            props,
            totals: (mut fx, mut fz, mut m),
            downwash_rad: eps,
            qbar,
            aerodynamics,
        } = front;
        let alpha = d.alpha_rad;

        // 4. horizontal tail, split the same way; the elevator adds a plain-flap lift,
        // drag and moment increment (the tail's angle of attack is the geometric one)
        let tl = &s.tail;
        // the constants built with the vehicle, unless the description was edited since
        let elevator = if self.elevator.chord_ratio == tl.elevator_chord_ratio {
            self.elevator
        } else {
            ControlSurface::new(tl.elevator_chord_ratio)
        };
        let tail = self.lifting_surface(
            &self.tail,
            &SurfaceGeometry {
                x_m: tl.x_m,
                z_m: tl.z_m,
                span_m: tl.span_m,
                chord_m: tl.chord_m,
                area_m2: self.tail_area_m2,
                incidence_rad: -eps + tl.incidence_deg.to_radians(),
                control: Some((elevator, elevator_rad)),
            },
            (u, w, q),
            &props,
            (&mut fx, &mut fz, &mut m),
        );
        let (st_im, atf) = (tail.immersed_area_m2, tail.alpha_free_rad);
        d.tail_immersed_fraction = st_im / self.tail_area_m2;
        d.alpha_tail_free_rad = atf;
        d.alpha_tail_geometric_rad = if st_im.val() > 0.0 {
            immersed_angle(
                tail.alpha_area_sum.div_r(st_im),
                atf,
                st_im / self.tail_area_m2,
            )
        } else {
            atf
        };
        d.alpha_tail_rad = d.alpha_tail_geometric_rad;

        // 5. fins, one behind each propeller when counts match (else in the free stream)
        let fins = &s.fins;
        let mounts = &s.propulsion.mounts;
        let behind = fins.count == n_p;
        for k in 0..fins.count {
            // fins behind mounts at one position see the same flow: one drag, counted
            let same = |j: usize| {
                !behind || (mounts[j].x_m == mounts[k].x_m && mounts[j].z_m == mounts[k].z_m)
            };
            if (0..k).any(same) {
                continue;
            }
            let count = (k..fins.count).filter(|&j| same(j)).count() as f64;
            let ind = if behind {
                slipstream(
                    radius,
                    mounts[k].x_m - fins.x_m,
                    u,
                    props[k].induced_velocity_m_s,
                )
                .induced_m_s
            } else {
                zero
            };
            let (uf, wf) = (u + ind, w - q * fins.x_m);
            let vf = uf.hypot_r(wf);
            if vf.val() > 1e-9 {
                let dr = vf * (0.5 * rho * count) * fins.area_m2 * fins.cd0; // D / V
                fx -= dr * uf;
                fz -= dr * wf;
                m += dr * fins.x_m * wf;
            }
        }

        // 6. fuselage and gear
        let v = d.airspeed_m_s;
        if v.val() > 1e-9 {
            let dd = qbar
                * (self.fuselage_cd(alpha) * s.fuselage.frontal_area_m2 + self.gear_drag_area_m2);
            fx -= (dd * u).div_r(v);
            fz -= (dd * w).div_r(v);
            m += qbar * s.fuselage.volume_m3 * (alpha * 2.0).sin();
        }

        Front {
            d,
            props,
            totals: (fx, fz, m),
            downwash_rad: eps,
            qbar,
            aerodynamics,
        }
    }

    /// The motor and the totals, after [`Vehicle::forces_rear`].
    fn forces_finish<T: Real, const C: usize>(
        &self,
        rear: Front<T, C>,
        x: &[T; 7],
        ctl: &[T; 2],
    ) -> Diagnostics<T> {
        let mut d = rear.d;
        let n_p = self.spec.propulsion.mounts.len();
        self.finish(&mut d, ctl, x[6], n_p, rear.totals);
        d
    }

    /// Motor outputs and force totals into the diagnostics.
    fn finish<T: Real>(
        &self,
        d: &mut Diagnostics<T>,
        ctl: &[T; 2],
        omega: T,
        n_p: usize,
        (fx, fz, m): (T, T, T),
    ) {
        let mo = if self.switches.propulsion {
            self.motor(ctl[1], omega)
        } else {
            let z = T::cst(0.0);
            MotorOutput {
                torque_nm: z,
                current_a: z,
                power_w: z,
            }
        };
        d.motor_torque_nm = mo.torque_nm;
        d.motor_current_a = mo.current_a;
        d.electrical_power_w = mo.power_w * n_p as f64;
        d.x_force_n = fx;
        d.z_force_n = fz;
        d.pitch_moment_nm = m;
    }

    /// One lifting surface (main wing or horizontal tail), equation-(9) style: behind
    /// each propeller the slipstream at the surface's quarter chord (`s = x_p - x`)
    /// has growth factor `k_s` and diameter `d_s`; the immersed width is `d_s` (clipped
    /// to the span, overlaps shared), the immersed portions see
    /// `(U + Q z + k_s v0, W - Q x)`, the free rest `(U + Q z, W - Q x)`. Forces and
    /// moments about the CG are added to `acc` (immersed portions first, then the free
    /// part); the area-weighted sums the diagnostics and the downwash need are returned.
    ///
    /// Rule for four changes that keep every bit (issue 14, session 21), written before
    /// they were measured. Seen before: in the value evaluation the slipstream's growth
    /// factor `k_s = 1 + s / sqrt(s^2 + R^2)`, a constant of the geometry computed at
    /// every call (three per evaluation), is ~13 % of this function's samples; the
    /// atan2's derivative part `atan(n / d)` of a fraction with no real part (the libm
    /// `atan` ~1.5 % of a four-direction evaluation) is the fraction itself through the
    /// second order (measured: the model hash unchanged, four-direction instructions
    /// 19 164 -> 18 814); the network's stack buffers are zeroed for 256 centres where
    /// the default network has 120. The changes: (1) `k_s` of every mount and surface
    /// (wing, tail, fins) computed once with the vehicle, (2) `atan2_r` without the
    /// `atan` for first- and second-order duals, (3) the network's stack buffers for
    /// 128 centres (larger networks allocate, as beyond 256 today), (4) the elevator's
    /// deflection terms (`sin delta`, the efficiency) computed once per evaluation for
    /// both tail portions. Adopted, all four or none, if (a) `examples/model_hash.rs`
    /// gives today's eight hashes; (b) instructions per evaluation
    /// (`examples/eval_loop.rs` under callgrind, the difference of 3 000 and 1 000
    /// evaluations) fall by at least 2 % for the value and for the four-direction
    /// duals; (c) the workspace's tests pass; (d) the criterion median of
    /// `trim_grid_default_all_four` is lower than today's over four runs of each
    /// build, alternated.
    ///
    /// Measured (session 21): **not adopted**, by (b). (a) held (the eight hashes
    /// unchanged), but the instructions per evaluation fell by 1.1 % for the value
    /// (7 595 -> 7 512) against 3.2 % for the four-direction duals (19 162 -> 18 544)
    /// and the second-order ones (306 984 -> 297 194): the value's savings are a few
    /// long-latency instructions (square roots, divisions, a `sin`) and a `memset`,
    /// which an instruction count barely sees. (c) and (d) were not run.
    fn lifting_surface<T: Real, const C: usize>(
        &self,
        curves: &WingCurves,
        g: &SurfaceGeometry<T>,
        (u, w, q): (T, T, T),
        props: &[PropellerOutput<T>; C],
        (fx, fz, m): Totals<'_, T>,
    ) -> SurfaceLoads<T> {
        let s = &self.spec;
        let rho = s.environment.rho_kg_m3;
        let radius = self.propeller.radius_m();
        let n_p = s.propulsion.mounts.len().min(C);
        let zero = T::cst(0.0);
        let (ul, wl) = (u + q * g.z_m, w - q * g.x_m);
        let mounts = &s.propulsion.mounts;
        // mounts at one position (x, z) (the reference's pair, side by side) put the same
        // slipstream on the surface: it is computed once, and their immersed portions,
        // which see the same flow, are one portion of their summed area
        let mut first = [0usize; C];
        let mut widths = [zero; C];
        let mut induced = [zero; C];
        let skewed = s.propulsion.slipstream == SlipstreamPath::Skewed;
        for (i, mt) in mounts.iter().enumerate().take(C) {
            first[i] = (0..i)
                .find(|&j| mounts[j].x_m == mt.x_m && mounts[j].z_m == mt.z_m)
                .unwrap_or(i);
            if first[i] < i {
                (widths[i], induced[i]) = (widths[first[i]], induced[first[i]]);
                continue;
            }
            let (dist, u_p, v0) = (
                mt.x_m - g.x_m,
                u + q * mt.z_m,
                props[i].induced_velocity_m_s,
            );
            let st = slipstream(radius, dist, u_p, v0);
            widths[i] = st.diameter_m;
            if skewed {
                // the crossflow carries the tube off the surface's plane
                let w_mid = w - q * (0.5 * (mt.x_m + g.x_m));
                let centre = crossflow_offset_m(radius, dist, u_p, w_mid, v0) + mt.z_m;
                widths[i] *= immersed_span_fraction(-centre + g.z_m, st.diameter_m);
            }
            induced[i] = st.induced_m_s;
        }
        immersed_widths(mounts, g.span_m, &mut widths);
        let mut areas = [zero; C];
        for i in 0..n_p {
            let area = widths[i] * g.chord_m;
            if area.val() > 0.0 {
                areas[first[i]] += area;
            }
        }
        let mut out = SurfaceLoads {
            immersed_area_m2: zero,
            alpha_area_sum: zero,
            q_area_sum: zero,
            speed_area_sum: zero,
            sq_eps: zero,
            sq: zero,
            alpha_free_rad: zero,
            q_free_pa: zero,
        };
        for i in 0..n_p {
            let area = areas[i];
            if area.val() <= 0.0 {
                continue;
            }
            let (ui, wi) = (ul + induced[i], wl);
            let p = self.surface(curves, ui, wi, g, area, rho);
            *fx += p.fx;
            *fz += p.fz;
            *m += p.m + p.fx * g.z_m - p.fz * g.x_m;
            out.immersed_area_m2 += area;
            out.alpha_area_sum += p.alpha * area;
            out.q_area_sum += p.q * area;
            out.speed_area_sum += (ui * ui + wi * wi).sqrt() * area;
            out.sq_eps += area * p.q * p.cl / (PI * curves.aspect_ratio);
            out.sq += area * p.q;
        }
        let s_free = (-out.immersed_area_m2 + g.area_m2).max_r(zero);
        let p = self.surface(curves, ul, wl, g, s_free, rho);
        *fx += p.fx;
        *fz += p.fz;
        *m += p.m + p.fx * g.z_m - p.fz * g.x_m;
        out.sq_eps += s_free * p.q * p.cl / (PI * curves.aspect_ratio);
        out.sq += s_free * p.q;
        out.alpha_free_rad = p.alpha;
        out.q_free_pa = p.q;
        out
    }

    /// Forces of one lifting-surface portion of `area` at local velocity `(u, w)`.
    #[inline]
    fn surface<T: Real>(
        &self,
        curves: &WingCurves,
        u: T,
        w: T,
        g: &SurfaceGeometry<T>,
        area: T,
        rho: f64,
    ) -> Portion<T> {
        let v2 = u * u + w * w;
        let a = speed_and_angle(u, w, v2).1 + g.incidence_rad;
        let qd = v2 * (0.5 * rho);
        let zero = T::cst(0.0);
        if area.val() <= 0.0 || v2.val() < 1e-18 {
            return Portion {
                fx: zero,
                fz: zero,
                m: zero,
                alpha: a,
                q: qd,
                cl: zero,
            };
        }
        let v = v2.sqrt();
        let c = match g.control {
            Some((ref elevator, delta)) => curves.coeffs_with_control_surface(a, elevator, delta),
            None => curves.coeffs(a),
        };
        let (l, dr) = (qd * area * c.cl, qd * area * c.cd);
        // lift perpendicular to the local velocity, drag along it
        Portion {
            fx: (l * w - dr * u).div_r(v),
            fz: (-(l * u) - dr * w).div_r(v),
            m: qd * area * g.chord_m * c.cm,
            alpha: a,
            q: qd,
            cl: c.cl,
        }
    }
}

/// Immersed fraction of a surface below which its immersed angle of attack (the angle
/// the stall limits of Table 2 constrain) blends into the free part's, so that the
/// constrained angle stays continuous (with a continuous slope) as the slipstream
/// leaves the surface (the private `immersed_angle` of this module).
pub const IMMERSED_BLEND_FRACTION: f64 = 0.10;

/// The angle of attack the stall constraints see on a surface split by the
/// slipstream: the immersed portions' area-weighted mean `a_im` while at least
/// [`IMMERSED_BLEND_FRACTION`] of the surface is immersed; below, blended into the free
/// part's angle `a_free` by the smooth step `w = 3 t^2 - 2 t^3`, `t = fraction / 0.10`,
/// so that it reaches `a_free` (the angle of a surface with no immersed part)
/// continuously, with a continuous slope, as the slipstream leaves the surface (the
/// skewed path at high incidence). Without the blend the angle jumps from the
/// immersed mean to the free angle where the last immersed area vanishes (measured:
/// the tail's from -10 to -30 deg between two nodes of an inbound transition), a
/// discontinuous constraint that stopped the SQP. The straight slipstream never
/// immerses less than 10 % of the reference wing or tail, so the paper set is unchanged.
#[inline]
fn immersed_angle<T: Real>(a_im: T, a_free: T, fraction: T) -> T {
    let t = fraction.val() / IMMERSED_BLEND_FRACTION;
    if t >= 1.0 {
        return a_im;
    }
    let w = tailsit_aero::wing::smoothstep(fraction * (1.0 / IMMERSED_BLEND_FRACTION));
    a_im * w + a_free * (-w + 1.0)
}

/// Speed and flow angle `atan2(w, u)` of a velocity `(u, w)` with `v2 = u^2 + w^2`.
/// At rest (`v2 < 1e-18`) neither has a derivative (the speed has a kink, the angle
/// is undefined); both are returned as constants there, which is right for every
/// force (they vanish as `V^2`) and keeps the derivatives finite in hover.
#[inline]
fn speed_and_angle<T: Real>(u: T, w: T, v2: T) -> (T, T) {
    if v2.val() < 1e-18 {
        (T::cst(v2.val().sqrt()), T::cst(w.val().atan2(u.val())))
    } else {
        (v2.sqrt(), w.atan2_r(u))
    }
}

/// Forces of one lifting-surface portion: `F_x`, `F_z`, its own moment about its
/// quarter chord, its angle of attack, dynamic pressure and lift coefficient.
struct Portion<T> {
    fx: T,
    fz: T,
    m: T,
    alpha: T,
    q: T,
    cl: T,
}

/// Immersed widths: each slipstream interval `[y - d/2, y + d/2]` clipped to the
/// span; where two intervals overlap, the overlap is shared equally.
fn immersed_widths<T: Real, const C: usize>(
    mounts: &[crate::spec::PropellerMount],
    span: f64,
    widths: &mut [T; C],
) {
    let n = mounts.len().min(C);
    let half = T::cst(0.5 * span);
    let zero = T::cst(0.0);
    let mut iv = [(zero, zero); C];
    for i in 0..n {
        let (lo, hi) = (
            -(widths[i] * 0.5) + mounts[i].y_m,
            widths[i] * 0.5 + mounts[i].y_m,
        );
        iv[i] = (lo.max_r(-half), hi.min_r(half));
        widths[i] = (iv[i].1 - iv[i].0).max_r(zero);
    }
    for i in 0..n {
        for j in (i + 1)..n {
            let ov = (iv[i].1.min_r(iv[j].1) - iv[i].0.max_r(iv[j].0)).max_r(zero);
            widths[i] -= ov * 0.5;
            widths[j] -= ov * 0.5;
        }
    }
}

#[cfg(test)]
mod split_tests {
    use super::*;
    use std::cell::RefCell;
    use tailsit_aero::HldConfig;

    type D6 = Dual2SVec64<6>;

    /// Every number of `a` and `b` equal (a zero's sign not counted).
    fn same(a: &D6, b: &D6) -> bool {
        let (ga, ha) = tailsit_aero::real::gradient_hessian(a);
        let (gb, hb) = tailsit_aero::real::gradient_hessian(b);
        a.re == b.re && ga == gb && ha == hb
    }

    #[test]
    fn the_split_second_order_build_up_gives_the_whole_ones_numbers() {
        // `forces_six2` (propellers and wing in four directions, the rear in five, the
        // motor in six) against the build-up in six directions throughout, every
        // diagnostic entry by entry: cruise, near hover, stalled, reverse flow,
        // windmilling, pitching, with and without slipstream on the tail
        let states: [([f64; 7], [f64; 2]); 6] = [
            ([15.0, 1.0, 0.05, 0.0, 0.0, 0.0, 450.0], [0.02, 6.0]),
            ([0.01, -0.02, 1.5, 0.0, 0.0, 0.0, 560.0], [-0.1, 6.7]),
            ([6.0, 5.0, 0.7, 0.3, 0.0, 0.0, 500.0], [0.3, 8.0]),
            ([-3.0, 2.0, 1.7, -0.5, 0.0, 0.0, 400.0], [-0.4, 5.0]),
            ([18.0, 0.5, 0.0, 0.0, 0.0, 0.0, 120.0], [0.0, 4.0]),
            ([9.0, -4.0, 0.4, 1.2, 0.0, 0.0, 700.0], [0.5, 9.5]),
        ];
        let dir = [Some(0), Some(1), None, Some(2), None, None, Some(3)];
        let mut compared = 0;
        for hld in HldConfig::ALL {
            let v = Vehicle::reference(hld).unwrap();
            for (x, c) in states {
                let x6: [D6; 7] = std::array::from_fn(|i| match dir[i] {
                    Some(k) => D6::from_re(x[i]).derivative(k),
                    None => D6::from_re(x[i]),
                });
                let u6: [D6; 2] = [
                    D6::from_re(c[0]).derivative(4),
                    D6::from_re(c[1]).derivative(5),
                ];
                let split = v.forces_six2(&x6, &u6);
                let whole = v.forces_generic(&x6, &u6);
                let (a, b) = (RefCell::new(Vec::new()), RefCell::new(Vec::new()));
                split.map(|z| a.borrow_mut().push(*z));
                whole.map(|z| b.borrow_mut().push(*z));
                for (k, (p, q)) in a.borrow().iter().zip(b.borrow().iter()).enumerate() {
                    assert!(
                        same(p, q),
                        "{hld:?} at {x:?}, {c:?}: diagnostic {k} differs"
                    );
                    compared += 1;
                }
                assert_eq!(split.in_model_range, whole.in_model_range);
            }
        }
        assert_eq!(compared, 4 * 6 * 24);
    }
}
