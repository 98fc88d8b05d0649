//! A first-order dual number over four directions whose derivative part is always
//! stored ([`DenseDual4`]): the trim's scalar (`tailsit_dynamics::Dual4`).
//! Also its six- and twelve-direction kin ([`DenseDual6`], [`DenseDual12`]: the
//! first-order lift and `tailsit_dynamics::Dual1`). Second-order duals over six
//! directions were measured and not adopted (the rules below; their code is in
//! abf329d and ba9142f, the full Hessian, and e008999, its upper triangle).
//!
//! num-dual's [`num_dual::DualSVec64`] keeps its derivative part as an `Option` (absent
//! for a constant), so every operation first matches on the two operands' parts and
//! moves a 40-byte option around. Here the part is a plain `[T; 4]` (zero for a
//! constant) and every operation is straight-line code the compiler vectorises. The
//! arithmetic is num-dual's, term for term and in the same order (the product rule
//! `a' b + b' a`, the quotient rule `(a' b - b' a) / b^2` through the reciprocal, the
//! chain rule `f'(a) a'`, and every elementary function from num-dual's own
//! `impl_first_derivatives!`), so real parts are bit for bit num-dual's and derivative
//! parts differ at most where num-dual skips an absent part: in the sign of a zero
//! (`0 - 0` is `+0`, num-dual's negated absent part `-0`), or where a constant is
//! multiplied by a non-finite number.
//!
//! Adoption rule (written before the measurements that judge it, session 24):
//! [`DenseDual4`] becomes the model's four-direction scalar (`tailsit_dynamics::Dual4`)
//! if (1) at the states of `examples/model_hash.rs` (both model sets, the four
//! configurations) every real part of the four-direction evaluation (state derivative
//! and diagnostics) equals num-dual's bit for bit and every derivative part equals it
//! up to the sign of a zero; (2) the instructions per four-direction state derivative
//! (`valgrind --tool=callgrind`, `examples/eval_loop.rs`, the difference of two `N`)
//! fall by at least 5 %; and (3) criterion's `trim_grid_default_all_four`, run old, new,
//! old, new, is lower for the new build in both pairs. Otherwise num-dual's type stays.
//!
//! Measured (session 24): **not adopted**, by (2). (1) held: the 16 000 lines of
//! `examples/dual4_dump.rs` identical, signs of zeros included. (2) failed: 18 423 ->
//! 19 669 instructions per four-direction state derivative (+6.8 %), of which 3 383 are
//! the `memset` that builds the force build-up's per-propeller arrays (16 entries each,
//! a dual of 40 bytes always written where num-dual writes only an empty option's tag;
//! valgrind counts `rep stosb` byte by byte); the rest fell 18 190 -> 16 286 (-10.5 %).
//! (3) was not judged (one noisy round, old / new / old / new: 2.94 / 2.40 / 2.49 /
//! 2.50 us per four-direction evaluation).
//!
//! Rule for a second variant (written before it was measured, session 24):
//! [`DenseDual4`] as the four-direction scalar together with the force build-up
//! generic over its per-propeller arrays' capacity, compiled for 4 and for
//! `MAX_PROPELLERS` (16), a vehicle of up to 4 propellers (the reference has 2) taking
//! the small copy (the session-19 variant of `tailsit_dynamics::forces`, not adopted
//! alone: four directions -9.2 %, the value -2.4 % against the 4 % its rule asked of
//! both). Adopted if (1) the lines of `examples/dual4_dump.rs` are identical to
//! today's build's and `examples/model_hash.rs` prints today's `all 38bfe0b9f98fd3c5`;
//! (2) the instructions per four-direction state derivative (callgrind,
//! `examples/eval_loop.rs`, the difference of two `N`) fall by at least 5 % and those
//! per value do not rise; (3) criterion's `trim_grid_default_all_four`, run old, new,
//! old, new, is lower for the new build in both pairs; (4) the workspace's tests pass
//! unchanged.
//!
//! Measured (session 24): **adopted**. (1) the 16 000 dump lines identical and the
//! model hash `all 38bfe0b9f98fd3c5`; (2) instructions per four-direction state
//! derivative 18 423 -> 16 778 (-8.9 %), per value 7 180 -> 6 958 (-3.1 %); (3) the four
//! trim grids 358.5 / 298.7 / 303.4 / 270.2 ms (old, new, old, new); (4) the
//! workspace's tests and the Python suite pass (`scripts/test-all.sh`). Beside them,
//! alternated: one four-direction state derivative (`derivative_dual4_metamodel`, which
//! until then measured num-dual's type, now the model's `Dual4`; eight rounds) old
//! 2.25 / 2.22 / 2.24 / 2.29 us, new 2.07 / 3.77 / 1.99 / 2.01 us; one trim point from
//! the default guess 13.0 / 12.2 / 19.4 / 13.2 us (old, new, old, new).
//!
//! Rule for the first-order lift (written before it was measured, session 24): the
//! same dense storage over six and twelve directions ([`DenseDual6`], [`DenseDual12`])
//! as the force build-up's scalar in the first-order chain rule through its six inputs
//! (`tailsit_dynamics`' `build_up_six`) and as `tailsit_dynamics::Dual1` (the shooting
//! intervals, the path rows' Jacobians, `Dynamics::jacobians`). Adopted if (1)
//! `examples/model_hash.rs` prints `all 38bfe0b9f98fd3c5` (its Jacobians come from
//! that path) and the five paper cases at 80 nodes (`examples/transition.rs`) end with
//! the same iterations and objectives as before; (2) the instructions per
//! twelve-direction first-order state derivative (callgrind, `examples/eval_loop.rs`
//! `MODE=dual1`, the difference of two `N`) fall by at least 5 %; (3) the five cases'
//! summed wall time, run old, new, old, new, is lower for the new build in both
//! pairs; (4) the workspace's tests pass unchanged.
//!
//! Measured (session 24): **not adopted as written**, by (1): the model hash moved
//! (`all ddafc9a339ede17d`). A dump of every Jacobian entry at the hash's 16 000 states
//! (A, B and 24 diagnostics' gradients) differs in 1 584 entries of 355 lines, every one
//! a zero of the other sign (no value differs): where num-dual skips an absent part,
//! the dense sum adds a zero of its own sign. (2)..(4) were not measured then.
//!
//! Rule for the same change with signs of zeros allowed (written after (1) above was
//! seen, before (2)..(4) were run; the DenseDual4 rule allowed them from the start):
//! adopted if (1') every Jacobian entry at the hash's states (`A`, `B`, the
//! diagnostics' gradients) equals today's as a number (`-0 == +0`), the values and
//! second-order parts of the hash unchanged, and the five paper cases at 80 nodes end
//! with the same iterations and objectives as before; and (2), (3), (4) as above.
//!
//! Measured (session 24): **not adopted**, by (2). (1') held as far as it was run (the
//! same numbers; the hash without its Jacobians unchanged, `SKIP=jacobians`:
//! `all 3a27b01d58730dae`); (2) 24 414 -> 23 337 instructions per twelve-direction
//! first-order state derivative (-4.4 %, the rule asks 5 %): 2 512 of the new build's
//! are the `memset` of a whole `Diagnostics<Dual1>` (24 duals of 104 bytes) that
//! `eom_inputs` builds for the five fields the equations of motion read.
//!
//! Rule for a third variant (written before it was measured, session 24): the same
//! change, and the equations of motion read their five inputs from a struct of their
//! own (`EomInputs`: the two forces, the pitching moment, the motor and propeller
//! torques) instead of a `Diagnostics` with every other field zero (the same
//! arithmetic). Adopted on (1'), (2), (3) and (4) above.
//!
//! Measured (session 24): **adopted**. (1') every Jacobian entry the same number
//! (`tools/compare_dumps.py` on two `examples/jac_dump.rs`: 1 584 zeros of the other
//! sign, no value), the hash without the Jacobians `all 3a27b01d58730dae` unchanged,
//! the five paper cases the same iterations and objectives (177 / 312 / 425 / 509 /
//! 626; 1.39360, 2.43516, 45.06207, 30.40531, 10.64991); (2) 24 414 -> 20 838
//! instructions per twelve-direction first-order state derivative (-14.6 %); (3) the
//! five cases' summed wall 32.44 / 30.74 / 33.64 / 32.34 s (old, new, old, new); (4)
//! `scripts/test-all.sh` passes. The model hash with its Jacobians is now
//! `all ddafc9a339ede17d`.
//!
//! Rule for the second-order lift (written before it was measured, session 25): a
//! second-order dual over six directions whose gradient and Hessian are always stored
//! (`DenseDual2x6`: the real part, 6 and 36 numbers), with num-dual's `Dual2Vec`
//! arithmetic term for term (the product, quotient and chain rules in num-dual's order,
//! every elementary function from num-dual's `impl_second_derivatives!`), as the force
//! build-up's scalar in the second-order lift (`tailsit_dynamics`' `build_up_six2`, read
//! by its `Lift2::second`) instead of `Dual2SVec64<6>`. Seen before: the build-up in
//! `Dual2SVec64<6>` is 79 % of a twelve-direction second-order state derivative
//! (234 600 of 297 700 instructions, callgrind, `examples/eval_loop.rs MODE=dual2`), and
//! the element Hessians 38 % of the single-start clean fastest outbound at 80 nodes on
//! one thread (0.668 of 1.734 s, the solver's own timers). Adopted if (1) a test
//! evaluates the build-up in both types at seeded states of both model sets and of a
//! six-propeller vehicle and finds every real part equal bit for bit and every gradient
//! and Hessian entry the same number (a zero may differ in sign), and the five paper
//! cases at 80 nodes (the default multi-start, `examples/transition.rs`) end with
//! today's iterations and objectives (177 / 312 / 425 / 509 / 626; 1.39360, 2.43516,
//! 45.06207, 30.40531, 10.64991); (2) the instructions per twelve-direction
//! second-order state derivative (`MODE=dual2`, the difference of two `N`) fall by at
//! least 10 %; (3) the single-start clean fastest outbound at 80 nodes on one thread
//! (`STARTS=1 RAYON_NUM_THREADS=1`), run old, new, old, new, reports less Hessian time
//! and less wall time for the new build in both pairs; (4) `scripts/test-all.sh`
//! passes. Otherwise num-dual's type stays.
//!
//! Measured (session 25): **not adopted**, by (3). (1) held: the test
//! `the_dense_second_order_dual_gives_num_duals_numbers_through_the_build_up`
//! (`tailsit_dynamics`' tests, commit abf329d) passed, and the five paper cases ended with today's
//! iterations and objectives; (2) held: 297 755 -> 253 495 instructions per
//! twelve-direction second-order state derivative (-14.9 %; the build-up 234 600 ->
//! 191 000, its lifting surfaces 146 000 -> 108 600); (3) failed in its first pair:
//! old 1.631 s (Hessians 0.625 s), new 1.808 s (0.655 s), then old 1.818 s (0.730 s),
//! new 1.794 s (0.649 s). Single runs of this solve move by ~10 % with the machine's
//! phase, more than a ~12 % cut of its Hessians (~35 % of it) can show.
//!
//! Rule for a second variant (written after the first variant's figures above were
//! seen, before this variant was built or run): the same six-direction type in the
//! build-up, and the model's twelve-direction second-order scalar
//! (`tailsit_dynamics::Dual2`: the shooting intervals' RK4 stages, the equations of
//! motion, the element Lagrangians of the transition's Hessians) dense as well
//! (`DenseDual2x12`, the same arithmetic). Adopted if (1') a test evaluates the model
//! directly in both twelve-direction types (`derivative_generic`, inputs with
//! gradients and Hessians of their own, as inside an RK4 stage) at seeded states of
//! both model sets and finds every real part equal bit for bit and every gradient and
//! Hessian entry the same number, the test of (1) passes, and the five paper cases at
//! 80 nodes end with today's iterations and objectives; (2') the instructions per
//! twelve-direction second-order state derivative (`MODE=dual2`) fall by at least
//! 20 % from today's 297 755; (3') the single-start clean fastest outbound at 80 nodes
//! on one thread, run old, new four times alternated: the new build's median Hessian
//! time at least 10 % below the old's and its median wall time lower; (4)
//! `scripts/test-all.sh` passes.
//!
//! Measured (session 25): **not adopted**, by (2'). Instructions per twelve-direction
//! second-order state derivative 297 755 -> 247 105 (-17.0 %, the rule asks 20 %): the
//! second type cut the equations of motion in twelve directions 36 100 -> 22 100 and
//! the `memcpy` 56 300 -> 48 200 (num-dual's build 62 800), 2.1 points more than the
//! first variant's 14.9 %; the dense six-direction build-up's `memset` (~15 000 per
//! evaluation, counted byte by byte) stays. (3') was not run. The model keeps num-dual's
//! second-order types, and the dense second-order type was removed with its tests (the
//! type, its unit test against num-dual and the test through the build-up are in
//! abf329d, for a later variant, whose rule must measure time over more than single
//! alternated runs).
//!
//! Rule for a third variant (written before it was built or measured, session 37): the
//! force build-up's six-direction second-order scalar in the lift (`build_up_six2`)
//! with its Hessian stored as its upper triangle (`DenseDual2x6`: the real part, 6 and
//! 21 numbers instead of num-dual's 1 + 6 + 36 behind two options), num-dual's
//! `Dual2Vec` arithmetic term for term: each stored entry `(i, j)`, `i <= j`, is the
//! expression num-dual computes for that entry, and num-dual's `(j, i)` entry is the
//! same products summed in the other order, which rounds the same. Seen before: the
//! element Hessians are 41 % of the single-start clean fastest outbound at 80 nodes on
//! one thread (0.464 of 1.135 s, the solver's timers, session 37), and the build-up in
//! `Dual2SVec64<6>` 79 % of a twelve-direction second-order state derivative (session
//! 25). Adopted if (1) a test evaluates the build-up in both types at seeded states of
//! both model sets and finds every real part equal bit for bit and every gradient and
//! Hessian entry the same number (a zero may differ in sign), and the five paper cases
//! at 80 nodes from one start on one thread (`STARTS=1 RAYON_NUM_THREADS=1
//! examples/transition.rs`) end with today's iterations and objectives (25 / 103 / 81 /
//! 166 / 93; 1.74910, 2.33297, 7.90553, 1.72418, 1.96580); (2) the instructions per
//! twelve-direction second-order state derivative (`MODE=dual2`, callgrind, the
//! difference of two `N`) fall by at least 15 %; (3) the five single-start cases on one
//! thread, the old and new builds alternated over three rounds: the new build's median
//! (over the rounds) of the five cases' summed Hessian time at least 10 % below the
//! old's, and its median summed wall time lower; (4) `scripts/test-all.sh` passes.
//!
//! Measured (session 37): **not adopted**, by (1), before anything was timed: the
//! premise is false. num-dual's product forms entry `(i, j)` as `(X + a_i b_j) + b_i
//! a_j` and entry `(j, i)` as `(X + a_j b_i) + b_j a_i`: the same two products added in
//! the other order *after* a third term, which does not round the same (floating-point
//! addition is not associative), so num-dual's Hessians are symmetric only to
//! round-off. The triangle reproduces num-dual's upper triangle bit for bit (the unit
//! test `the_dense_second_order_dual_has_num_duals_numbers_and_exact_hessians`, lower
//! entries within 1e-12 relative there: e.g. 3.7230135305641974 against
//! ...965); the lower triangle differs in the last bits.
//!
//! Rule for a fourth variant (written after (1) above was seen, before any
//! instruction count, timing or transition of the triangle was run, session 37): the
//! same type. Adopted if (1'') the test through the force build-up at seeded states of
//! both model sets finds every real part and gradient entry equal to num-dual's bit
//! for bit, every upper-triangle Hessian entry `(i, j)`, `i <= j`, the same number as
//! num-dual's `(i, j)`, and every lower one within 1e-12 relative (1e-300 absolute) of
//! num-dual's; the five paper cases at 80 nodes from one start on one thread end with
//! today's statuses and objectives within 1e-5 relative (1.74910, 2.33297, 7.90553,
//! 1.72418, 1.96580; the iterations may move: round-off moves the SQP's path), and the
//! default multi-start of the five (two cores) reports objectives within 1e-4 relative
//! of today's (1.74910, 2.32792, 6.11157, 1.72402, 1.375179); and (2), (3) and (4) as
//! above.
//!
//! Measured (session 37): **not adopted as written**, by (1''), before anything was
//! timed: through the build-up the real parts, the gradients and the upper triangles
//! are num-dual's numbers, but at a hover state one lower entry of num-dual's is 0
//! where its upper entry (and so the triangle's) is -4.2e-22: a cancellation, which an
//! entrywise relative tolerance cannot pass.
//!
//! Rule for a fifth variant (written after that failure was seen, before any
//! instruction count, timing or transition of the triangle was run, session 37): the
//! same type, with (1'') judging each lower entry normwise, within 1e-12 of the
//! largest entry of that quantity's Hessian (num-dual's); everything else as the fourth
//! rule. The transitions' clauses are the check that the round-off does not matter.
//!
//! Measured (session 37): **not adopted**, by its (1''), before anything was timed:
//! num-dual's own Hessians through the build-up are asymmetric by more than that (a
//! lower entry -0.15933619321549486 against its upper -0.15933619321367587, 1.1e-11
//! relative, 2.1e-12 of that Hessian's largest entry 0.874), the rounding of long sums
//! with cancellations taken in two orders; neither triangle is the more exact.
//!
//! Rule for a sixth variant (written after that was seen, before any instruction
//! count, timing or transition of the triangle was run, session 37): the same type,
//! with (1''') in place of (1''): through the build-up at seeded states of both model
//! sets and a many-propeller vehicle every real part, gradient entry and
//! upper-triangle Hessian entry is num-dual's number (so the triangle's Hessian is
//! num-dual's upper triangle, mirrored), and the transitions' clauses of the fourth
//! rule (five single-start cases: the same statuses, objectives within 1e-5 relative;
//! the default multi-start: within 1e-4 relative); (2), (3), (4) as before. Not
//! compared with num-dual's lower triangle, which differs from its upper one as above.
//!
//! Measured (session 37): **not adopted**, by (1'''). Its test passed; (2) held by far:
//! 297 842 -> 146 238 instructions per twelve-direction second-order state derivative
//! (-50.9 %). But of the five single-start cases (one thread, old / new) four ended
//! at today's objectives (iterations 25 / 22, 103 / 106, 81 / 83, 93 / 92) and the
//! slats flat inbound did not: `acceptable` at J 1.72428 after 146 iterations (KKT
//! 3.9e-6) against `optimal` at 1.72418 after 166 (5.8e-5 relative): the round-off of
//! the mirrored triangle moved the SQP's path there. Seen in that one round beside it,
//! not judged: the five cases' Hessian time 6.107 -> 3.873 s (0.63 x), wall 15.24 ->
//! 13.50 s. (3) and the multi-start clause were not run. The type, its tests and the
//! lift are in e008999; the lift went back to num-dual's `Dual2SVec64<6>`.
//!
//! Rule for a seventh variant (written before it was built or measured, session 37):
//! the sixth's type with the whole Hessian stored, flat (36 entries, row by row), each
//! entry num-dual's own expression for it (so num-dual's numbers, its asymmetry
//! included, as the session-25 type with its `[[T; 6]; 6]` gave them). Adopted if (1)
//! the test through the build-up (both model sets, a many-propeller vehicle) finds
//! every real part bit for bit and every gradient and Hessian entry, all 36, the same
//! number as num-dual's (a zero may differ in sign), and the five paper cases at 80
//! nodes from one start on one thread end with today's iterations and objectives (25 /
//! 103 / 81 / 166 / 93; 1.74910, 2.33297, 7.90553, 1.72418, 1.96580); (2) the
//! instructions per twelve-direction second-order state derivative (`MODE=dual2`,
//! callgrind, the difference of two `N`) fall by at least 15 % from 297 842; (3) the
//! five single-start cases on one thread, old and new builds alternated over three
//! rounds: the new build's median summed Hessian time at least 10 % below the old's
//! and its median summed wall time lower; (4) `scripts/test-all.sh` passes.
//!
//! Measured (session 37): **not adopted**, by (2). The test through the build-up
//! passed (all 36 entries num-dual's numbers). Instructions per twelve-direction
//! second-order state derivative against 297 842: 419 386 as first written (the
//! entries' loops divided their index by 6 and were not unrolled), 293 507 with an
//! index table (-1.5 %), 280 329 with the product, quotient and chain rules formed in
//! one pass per entry (-5.9 %; the rule asks 15 %). What the triangle saved is mostly
//! the moves: a number of 43 doubles (344 bytes) is copied by libc's `memcpy` at every
//! move (20.6 % of the instructions), one of 28 (224 bytes) by inline vector moves.
//! (3) was not run. The type, its tests and the lift are in ba9142f; the lift went
//! back to num-dual's `Dual2SVec64<6>`.
use num_dual::{DualNum, DualNumFloat, DualStruct};
use num_traits::{FloatConst, FromPrimitive, Inv, Num, One, Signed, Zero};
use std::fmt;
use std::iter::{Product, Sum};
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

macro_rules! dense_dual {
    ($name:ident, $eps:ident, $n:literal, $module:ident) => {
        #[doc = concat!("The derivative part of a [`", stringify!($name), "`]: ", stringify!($n), " directions, always stored.")]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct $eps<T>(pub [T; $n]);

        impl<T: DualNum> $eps<T> {
            #[inline(always)]
            fn zero() -> Self {
                $eps(std::array::from_fn(|_| T::zero()))
            }
        }

        impl<T: DualNum> Add<&$eps<T>> for $eps<T> {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: &Self) -> Self {
                $eps(std::array::from_fn(|i| self.0[i].clone() + &o.0[i]))
            }
        }
        impl<T: DualNum> Sub<&$eps<T>> for $eps<T> {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: &Self) -> Self {
                $eps(std::array::from_fn(|i| self.0[i].clone() - &o.0[i]))
            }
        }
        impl<T: DualNum> Add for $eps<T> {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: Self) -> Self {
                self + &o
            }
        }
        impl<T: DualNum> Sub for $eps<T> {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: Self) -> Self {
                self - &o
            }
        }
        impl<T: DualNum> Neg for $eps<T> {
            type Output = Self;
            #[inline(always)]
            fn neg(self) -> Self {
                $eps(self.0.map(|v| -v))
            }
        }
        impl<T: DualNum> AddAssign for $eps<T> {
            #[inline(always)]
            fn add_assign(&mut self, o: Self) {
                for (a, b) in self.0.iter_mut().zip(o.0) {
                    *a += b;
                }
            }
        }
        impl<T: DualNum> SubAssign for $eps<T> {
            #[inline(always)]
            fn sub_assign(&mut self, o: Self) {
                for (a, b) in self.0.iter_mut().zip(o.0) {
                    *a -= b;
                }
            }
        }
        impl<T: DualNum> MulAssign<T> for $eps<T> {
            #[inline(always)]
            fn mul_assign(&mut self, f: T) {
                for a in self.0.iter_mut() {
                    *a *= f.clone();
                }
            }
        }
        impl<T: DualNum> DivAssign<T> for $eps<T> {
            #[inline(always)]
            fn div_assign(&mut self, f: T) {
                for a in self.0.iter_mut() {
                    *a /= f.clone();
                }
            }
        }
        impl<T: DualNum> Mul<T> for $eps<T> {
            type Output = Self;
            #[inline(always)]
            fn mul(self, f: T) -> Self {
                $eps(self.0.map(|v| v * f.clone()))
            }
        }
        impl<T: DualNum> Mul<&T> for $eps<T> {
            type Output = Self;
            #[inline(always)]
            fn mul(self, f: &T) -> Self {
                self * f.clone()
            }
        }

        #[doc = concat!("A first-order dual number over ", stringify!($n), " directions with its derivative part always stored (see the module docs): `re + eps . e`.")]
        #[derive(Clone, Copy, Debug)]
        pub struct $name<T> {
            /// The real part.
            pub re: T,
            /// The derivatives in every direction.
            pub eps: $eps<T>,
        }

        impl<T: DualNum> $name<T> {
            /// A dual number from its parts.
            #[inline(always)]
            pub fn new(re: T, eps: $eps<T>) -> Self {
                Self { re, eps }
            }
            /// A constant (zero derivatives).
            #[inline(always)]
            pub fn from_re(re: T) -> Self {
                Self::new(re, $eps::zero())
            }
            /// The same number seeded as variable `index` (derivative one in direction
            /// `index`, zero in the others), as num-dual's `derivative`.
            #[inline]
            pub fn derivative(mut self, index: usize) -> Self {
                self.eps = $eps::zero();
                self.eps.0[index] = T::one();
                self
            }
            #[inline(always)]
            fn chain_rule(&self, f0: T, f1: T) -> Self {
                Self::new(f0, self.eps.clone() * f1)
            }
        }

        impl $name<f64> {
            /// A number with the given real part and derivatives.
            #[inline(always)]
            pub fn with_gradient(re: f64, eps: [f64; $n]) -> Self {
                Self::new(re, $eps(eps))
            }
            /// The derivatives in every direction.
            #[inline(always)]
            pub fn gradient(&self) -> [f64; $n] {
                self.eps.0
            }
        }

        /* product rule, as num-dual's */
        impl<T: DualNum> Mul<&$name<T>> for &$name<T> {
            type Output = $name<T>;
            #[inline(always)]
            fn mul(self, other: &$name<T>) -> $name<T> {
                $name::new(
                    self.re.clone() * other.re.clone(),
                    self.eps.clone() * other.re.clone() + other.eps.clone() * self.re.clone(),
                )
            }
        }

        /* quotient rule, as num-dual's (through the reciprocal) */
        impl<T: DualNum> Div<&$name<T>> for &$name<T> {
            type Output = $name<T>;
            #[inline(always)]
            fn div(self, other: &$name<T>) -> $name<T> {
                let inv = other.re.recip();
                $name::new(
                    self.re.clone() * inv.clone(),
                    (self.eps.clone() * other.re.clone() - other.eps.clone() * self.re.clone())
                        * inv.clone()
                        * inv,
                )
            }
        }

        impl<T: DualNum> fmt::Display for $name<T> {
            fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
                write!(f, "{} + [", self.re)?;
                for (i, v) in self.eps.0.iter().enumerate() {
                    if i > 0 {
                        write!(f, ", ")?;
                    }
                    write!(f, "{v}")?;
                }
                write!(f, "]ε")
            }
        }

        // every operation and elementary function from num-dual's own macros (the code that
        // defines its `DualVec`), so the arithmetic is the same term for term
        mod $module {
            use super::*;
            use num_dual::{
                chain_rule, first, forward_binop, impl_add_sub_rem, impl_assign_ops, impl_comparisons,
                impl_derivatives, impl_dual, impl_dual_struct, impl_first_derivatives, impl_float_const,
                impl_from_f, impl_from_primitive, impl_inv, impl_iterator, impl_neg, impl_num,
                impl_scalar_op, impl_signed, impl_zero_one, second, third, zeroth,
            };

            impl_first_derivatives!($name, [eps]);
            impl_dual!($name, [eps]);
        }
    };
}

dense_dual!(DenseDual4, Eps4, 4, derive4);
dense_dual!(DenseDual6, Eps6, 6, derive6);
dense_dual!(DenseDual12, Eps12, 12, derive12);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::real::{gradient, Real};
    use num_dual::DualSVec64;

    /// An expression using every kind of operation the model uses.
    fn expr<T: Real>(x: [T; 4]) -> T {
        let (s, c) = (x[0] * 0.7).sin_cos();
        let r = x[1].hypot_r(x[2]);
        let a = x[2].atan2_r(x[0] - 0.1);
        let q = (x[3] * x[3] + 1.0).sqrt().recip();
        let p = (x[1] * 0.3).exp() * x[3].powi(3) - x[0].powf(1.5);
        let mut acc = T::cst(0.25);
        acc += s * r - c / (x[3] + 2.0);
        acc -= a.tanh() * q;
        acc * p + (x[2] - x[1]).abs() + x[0].max_r(x[1]).div_r(x[3] + 3.0)
    }

    /// Seeded uniform numbers in `[lo, hi)` (64-bit LCG, the top 53 bits).
    fn uniform(seed: u64) -> impl FnMut(f64, f64) -> f64 {
        let mut s = seed;
        move |lo, hi| {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            lo + (hi - lo) * ((s >> 11) as f64 / (1u64 << 53) as f64)
        }
    }

    /// Each dense dual against num-dual's over as many directions, at 300 random
    /// points and seeds: the same bits, and derivatives against central differences.
    macro_rules! check {
        ($t:ident, $n:literal) => {{
            let mut uni = uniform(7);
            for _ in 0..300 {
                let x: [f64; 4] = [uni(0.2, 2.0), uni(-2.0, 2.0), uni(-2.0, 2.0), uni(0.1, 3.0)];
                let g: [[f64; $n]; 4] =
                    std::array::from_fn(|_| std::array::from_fn(|_| uni(-1.0, 1.0)));
                let dense = expr(std::array::from_fn(|i| $t::with_gradient(x[i], g[i])));
                let nd = expr(std::array::from_fn(|i| {
                    let mut z = DualSVec64::<$n>::from_re(x[i]);
                    z.eps = num_dual::Derivative::some(g[i].into());
                    z
                }));
                assert_eq!(dense.re.to_bits(), nd.re.to_bits());
                let (gd, gn) = (gradient(&dense), gradient(&nd));
                for k in 0..$n {
                    assert_eq!(gd[k].to_bits(), gn[k].to_bits(), "direction {k} at {x:?}");
                    // against central differences along the seeded direction
                    let h = 1e-6;
                    let at = |t: f64| expr(std::array::from_fn(|i| x[i] + t * g[i][k]));
                    let fd = (at(h) - at(-h)) / (2.0 * h);
                    assert!(
                        (fd - gd[k]).abs() <= 1e-6 * (1.0 + gd[k].abs()),
                        "{fd} {}",
                        gd[k]
                    );
                }
            }
        }};
    }

    #[test]
    fn the_dense_duals_have_num_duals_bits_and_exact_derivatives() {
        check!(DenseDual4, 4);
        check!(DenseDual6, 6);
        check!(DenseDual12, 12);
    }
}
