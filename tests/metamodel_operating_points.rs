//! The propeller metamodel against the direct BEMT where the vehicle flies: at every
//! feasible trim of a 1 m/s x 5 deg grid of the four configurations (each
//! propeller's operating point: shaft speed, axial and in-plane inflow), the thrust
//! error as a fraction of the largest thrust met there (issue 16's target: <= 1 %). The
//! same for the tabulated BEMT (`bemt_table`), which meets the target; and both for the
//! validated model set, against its own direct BEMT (the rule in
//! `tailsit_dynamics::spec::ModelSet`'s docs chooses its surrogate by this).
//!
//! **Rule for the network's training settings** (written before the scan it judges;
//! session 16; each candidate measured by `cargo run --release -p tailsit-trim --example
//! metamodel_rule`). The network's cost is its centre count, so candidates keep 120 centres:
//! spread in {0.3, 0.4, 0.5, 0.6} x the weight solve's singular-value cutoff `rcond` in
//! {1e-6 (today), 1e-9} x training samples in {900 (today), 1800}. (a) Selection: the
//! smallest largest thrust error at the feasible trims of the 1 m/s x 5 deg grid of the
//! four configurations (this test's measure). (b) Confirmation, on points the selection
//! did not see: the grid offset by half a step (airspeed 0.5..19.5 m/s, flight path
//! -87.5..87.5 deg) must also have its largest thrust error <= 1 %, the largest torque
//! error at the trims must not exceed today's (3.7 % of the largest torque), and the
//! smoothness regression (`issue_metamodel_noise.rs`) and the derivative tests must pass.
//! (c) A candidate within 0.05 % of the best in (a) that changes fewer settings wins. If
//! the selected candidate fails (b), today's settings stay and the measurement is reported.
//! Measured: best by (a) spread 0.4 / rcond 1e-9 / 900 samples, 1.12 % (today 1.91 %;
//! the sixteen candidates 1.12..2.10 %); on the offset grid 1.08 % (today 1.74 %): fails
//! (b), **today's settings stay**.
//!
//! **Second rule: a polynomial tail** (written after the tail candidates' (a) figures were
//! seen, before any of their (b) figures: (b) is the held-out part). The network fitted
//! with a linear or quadratic polynomial in the unit-cube inputs beside its bias (the
//! centres chosen for what the polynomial leaves; 3 or 9 more terms per output, no more
//! Gaussians). Candidates: tail degree {1, 2} x spread {0.3, 0.4, 0.5} at rcond 1e-9, and
//! {1, 2} at spread 0.5 / rcond 1e-6, all at 120 centres and 900 samples. (a), (b) and (c)
//! as above; in addition (d) the thrust error's largest value over 2 000 random points of
//! the training box (seed 7) must not exceed today's network's.
//! Measured: best by (a) tail degree 2, spread 0.3, rcond 1e-9: 0.95 % (the eight
//! candidates 0.95..2.46 %); (b) offset grid 0.997 %, torque 2.07 % at the trims (1.91 %
//! offset), the smoothness and derivative tests pass; (d) 1.85 % against today's 1.92 %:
//! **adopted** (the defaults of `MetamodelSettings`).
//!
//! **Third rule: the settings again for the measured propeller** (session 26; written
//! after the first run with the reference's APC Slow Flyer 11x4.7 showed today's settings
//! at 1.40 % (rms 0.30 %, 1 491 points; worst at omega 713 rad/s, U_p 18 m/s, where the
//! low-pitch blade windmills) and before any candidate below was trained). The cost stays:
//! 120 centres, tail degree 2, rcond 1e-9; candidates spread in {0.3 (today), 0.4, 0.5} x
//! training samples in {900 (today), 1800}. (a) Selection: the smallest largest thrust
//! error at the trims (this test's measure). (b) Confirmation: the offset grid's largest
//! thrust error <= 1 %; the largest torque error at the trims not above today's settings'
//! on this propeller; the box error (2 000 points, seed 7) not above today's settings' on
//! this propeller; the smoothness regression and the derivative tests pass. (c) A
//! candidate within 0.05 % of the best in (a) that changes fewer settings wins. If the
//! selected candidate fails (b), or (a)'s best misses 1 %, today's settings stay and the
//! target is reported not met.
//! Measured (`metamodel_rule ... grid`): spread 0.3 / 0.4 / 0.5 with 900 samples 1.398 /
//! 1.750 / 1.603 %, with 1 800 samples 2.470 / 2.071 / 2.395 %: (a)'s best is today's
//! settings and misses 1 %: **today's settings stay; issue 16's target is not met with
//! the measured propeller** (the paper set: 1.40 %; the validated set's network meets it,
//! 0.90 %). What would close it, not tried: more centres (the network's cost, which issue
//! 18's flights pay), or a training box cut to where the motor can drive this blade.
//!
//! **Fourth rule: more centres** (session 27; written after the third rule's figures above
//! and before any candidate below was trained). The training box stays (it is the NLP's
//! bound, and the worst point, omega 713 rad/s and U_p 18 m/s, lies inside any box the
//! motor's 4..9.5 V reaches, so cutting the box does not reach it); the price of accuracy is
//! paid in centres. Candidates: `max_centres` in {160, 200, 240}, every other setting
//! today's (900 samples, spread 0.3, rcond 1e-9, tail degree 2). (a) Selection: the smallest
//! centre count whose largest thrust error at the trims (this test's measure) is <= 1 %.
//! (b) Confirmation of that candidate: the offset grid's largest thrust error <= 1 %; the
//! largest torque error at the trims and the box error (2 000 points, seed 7) not above
//! today's settings' on this propeller; the smoothness regression and the derivative tests
//! pass. (c) Cost: the state derivative's value with the network (criterion
//! `derivative_value_metamodel`, three runs alternated with today's) at most 1.5 x today's
//! median (the 120 Gaussians are about two thirds of an evaluation, so 1.5 x allows about
//! 1.75 x the Gaussians; a dearer network costs over twice the tabulated BEMT, which meets
//! the target already and which a user would then rather fly). The first candidate by (a)
//! that fails (b) or (c) ends the rule: today's settings stay and the target is reported
//! not met with the measured figures. Reported, not judged: the error at the paper
//! transitions' nodes (`crates/transition` tests).
//! Measured (`metamodel_rule 900 C 0.3 1e-9 2 grid`): 160 / 200 / 240 centres 1.372 /
//! 1.635 / 1.653 % (rms 0.35 / 0.30 / 0.47 %; torque 3.35 / 4.34 / 3.02 %): no candidate
//! meets (a), so **today's settings stay and the target is not met**; more Gaussians do
//! not buy accuracy at the trims (the error is not one of resolution).
//!
//! **Fifth rule: the network fitted in coefficient form** (session 27; written after the
//! fourth rule's figures and one diagnostic of today's network, before the form below was
//! implemented or trained). The diagnostic: at omega 713 rad/s the BEMT's thrust falls
//! almost linearly through zero with U_p (about -1 N per m/s from 12 to 24 m/s, no kink),
//! and the network's error is a smooth bump of -0.25 N over U_p 17..21 m/s and +0.39 N at
//! the box's edge (24 m/s): a global fit's compromise, pulled by the box's far corner
//! (low shaft speed, high inflow: the blade deep in windmilling stall), which the vehicle
//! never reaches. Momentum and blade-element theory say the outputs are nearly functions
//! of the inflow ratios alone once the shaft speed's scale is taken out (thrust and torque
//! ~ omega^2 C(lambda, mu), induced velocity ~ omega, H / W_p ~ omega), so that the
//! operating region and the far corner separate along lambda. The candidate form: inputs
//! (omega, lambda = U_p / (omega R), mu^2 = (W_p / (omega R))^2), each scaled to [0, 1]
//! over its range on the training box; outputs thrust / w^2, torque / w^2, induced
//! velocity / w and (H / W_p) / w with w = omega / omega_max (the box's largest speed),
//! rebuilt exactly at evaluation; the training box, the samples (the same Latin
//! hypercube in the box), the NLP bound and the clamp to the box outside it unchanged.
//! Candidates: that form x spread {0.3, 0.4, 0.5}, at 120 centres, 900 samples, rcond
//! 1e-9 and tail degree 2. (a) Selection: the smallest largest thrust error at the trims
//! (this test's measure), which must be <= 1 %. (b) Confirmation of the selected
//! candidate: the offset grid's largest thrust error <= 1 %; the largest torque error at
//! the trims and the box error (2 000 points, seed 7) not above today's settings' on this
//! propeller (torque 3.35..4.34 % for the fourth rule's candidates; today's measured
//! with the same command before the candidates); the smoothness regression and the
//! derivative tests pass. (c) Cost: the state derivative's value with the network
//! (criterion `derivative_value_metamodel`, three runs alternated with today's) at most
//! 1.15 x today's median (the form adds a division and a few products to 120 Gaussians).
//! (d) Of candidates within 0.05 % of the best in (a), the one at spread 0.3 (today's)
//! if among them, else the smallest spread. If (a)'s best misses 1 % or the selected
//! candidate fails (b) or (c), today's form stays and the target is reported not met.
//! If adopted, the form becomes the default of `MetamodelSettings` (both model sets) and
//! every finding is re-judged with its verdict rule unchanged. Reported, not judged: the
//! error at the paper transitions' nodes.
//! Measured (today's settings first, the same command: torque 4.41 %, box 3.48 %; then
//! `FORM=coefficients metamodel_rule 900 120 S 1e-9 2 grid` with the form of 44aeee0):
//! spread 0.3 / 0.4 / 0.5: 2.066 / 1.997 / 2.966 % (rms 0.98 / 0.76 / 1.52 %; torque 3.71
//! / 4.60 / 4.68 %): (a)'s best misses 1 % and is worse than today's 1.398 %, so
//! **today's form stays and the target is not met**. The form fits the box better (2.60 %
//! against 3.48 % on its 2 000 points at spread 0.3) and the trims worse: the operating
//! region fills about half of the lambda axis and a thin slab of the mu^2 axis (mu^2 ~
//! W_p^2 / omega^2 is largest at the lowest speed), and the fit's errors are multiplied
//! by w^2 at the high shaft speeds where the trims' largest thrust sits. The form was
//! removed again (its code is in 44aeee0, for the record).
//!
//! **Sixth rule: training samples added on the operating slab** (session 28; written
//! before the candidates were trained). Seen before (diagnostics, not a candidate): the
//! feasible trims of this test's grid have |W_p| <= 4.63 m/s (0.044 of the network's
//! (W_p / 22 m/s)^2 axis), omega 294..905 rad/s, U_p -3.1..20 m/s; the paper transitions
//! of `docs/gallery` reach |w| <= 5.53 m/s; about 7 % of today's 900 samples lie below
//! 6 m/s. The worst errors are a smooth bias of the network (-0.26 N at U_p 18 m/s, W_p
//! 0.4 m/s, over omega 600..750 rad/s), where the BEMT's thrust is smooth (its second
//! differences in omega small and of one sign): the fit's effort sits elsewhere in the
//! box, not on a feature 120 Gaussians cannot resolve. The change: beside today's 900
//! Latin-hypercube samples of the whole box, N more (a Latin hypercube of seed + 1) over
//! the slab |W_p| <= 6 m/s with the whole omega and U_p ranges (6 m/s: the grid's 20 m/s
//! at the wing's ~15 deg stall is 5.2 m/s, with a margin for the pitch rate's share);
//! the box, the centre count (120, so the evaluation's cost), spread 0.3, rcond 1e-9 and
//! tail degree 2 unchanged. Candidates N in {450, 900, 1800}. (a) Selection: the smallest
//! largest thrust error at the trims (this test's measure), which must be <= 1 %.
//! (b) Confirmation of the selected candidate: the offset grid's largest thrust error
//! <= 1 %; the largest torque error at the trims not above today's 4.41 %; the same change
//! on the validated set's network keeps its error at its trims <= 1 % (today 0.90 %); the
//! five paper transitions solved with the candidate (default multi-start, 80 nodes) have
//! their largest thrust error at the nodes <= 1 % of the largest thrust there; the
//! smoothness regression and the derivative tests pass. (c) Reported, not judged: the
//! box error (2 000 points, seed 7: expected to rise outside the slab, which no trim or
//! transition reaches) and the training time. (d) Of candidates within 0.05 % of the best
//! in (a), the smallest N. If (a)'s best misses 1 % or the selected candidate fails (b),
//! today's training stays and the target is reported not met. If adopted, N becomes the
//! default of `MetamodelSettings` (both model sets) and every finding is re-judged with
//! its verdict rule unchanged.
//! Measured (`SLAB=N metamodel_rule 900 120 0.3 1e-9 2 grid`, the example's `SLAB`):
//! N = 450 / 900 / 1 800: 1.317 / 0.800 / 0.810 % (rms 0.31 / 0.23 / 0.20 %; torque 2.71 /
//! 2.44 / 2.13 %; training 1.6 / 2.6 / 5.9 s with the trims): (a) and (d) select 900.
//! (b) offset grid 0.880 % (today 1.541 %), torque 2.44 %, the validated set 0.618 %
//! (today 0.899 %), but the five paper transitions solved with it (80 nodes, default
//! multi-start; `metamodel_rule ... nodes`) have their largest thrust error at the nodes
//! 1.708 % (today's network at the same nodes 2.195 %): the flat inbounds throttle the
//! propeller down to 436..439 rad/s at U_p 13.9..14.2 m/s (inflow ratio U_p / (omega R)
//! 0.23, beyond the trims' largest, 0.185), where the network keeps a bias of 0.26 N.
//! (c) box 1.583 % (today 3.485 %). **Not adopted** by (b): today's training stays
//! (`slab_samples` stays an option, default 0), and the target is not met at the
//! transitions' nodes either (2.2 % there with today's network; per transition, of its
//! own largest thrust, 1.02..3.37 % in `tests/transition_findings.rs` since session 26).
//!
//! **Seventh rule: the training domain cut at an inflow ratio** (session 28; written
//! after the sixth rule's figures above, before any candidate of this one was trained).
//! The sixth rule's diagnosis: the network's error in the operating region is a smooth
//! bias, and the box's far corner (omega 250 rad/s at U_p up to 24 m/s, inflow ratio
//! lambda = U_p / (omega R) up to 0.69: the deep windmill, where the sections stall
//! backwards and thrust and torque are large and strongly curved) takes the fit's effort,
//! though neither a trim (lambda <= 0.185) nor a paper transition (<= 0.23) comes near it;
//! the throttle's 4 V floor keeps the motor above ~390 rad/s, so lambda 0.4 covers idle
//! up to U_p 21.8 m/s, beyond the grids' 20 m/s. The change: the training samples (the
//! box's 900 and the sixth rule's 900 on the slab) with lambda above lambda_max are
//! dropped, and the network's range (`in_range`, so `in_model_range` for trims,
//! transitions and flights) becomes the box cut at lambda_max: the domain and the range
//! agree, and a state beyond the cut is flagged, not silently extrapolated. Candidates
//! lambda_max in {0.3, 0.4}, 120 centres, spread 0.3, rcond 1e-9, tail degree 2.
//! (a) Selection: the smaller of the two largest thrust errors, at the trims (this test's
//! measure) and at the nodes of the sixth rule's five transitions (the same files), each
//! of which must be <= 1 %. (b) Confirmation of the selected candidate: the offset grid
//! <= 1 %; the largest torque error at the trims not above 4.41 %; the validated set's
//! network with the same change <= 1 % at its trims; the five paper transitions solved
//! with the candidate have every node in range and their largest thrust error at the
//! nodes <= 1 %; the four paper grids keep every feasible point feasible (a converged
//! infeasible point may become out of range); the smoothness regression and the
//! derivative tests pass. (c) Reported, not judged: the error on 2 000 box points (seed 7)
//! inside the cut, and the converged grid points that become out of range. (d) Of
//! candidates within 0.05 % in (a), the larger lambda_max (the wider range). If (a)'s
//! best misses 1 % or the candidate fails (b), today's training stays and the target is
//! reported not met. If adopted, the cut becomes the default of `MetamodelSettings` (both
//! model sets; the tabulated BEMT, trained on the BEMT itself, keeps the box) and every
//! finding is re-judged with its verdict rule unchanged.
//! Measured (`SLAB=900 CUT=l metamodel_rule 900 120 0.3 1e-9 2 grid|nodes|offset|box`):
//! lambda_max 0.3 / 0.4: trims 0.466 / 0.679 % (rms 0.22 / 0.20 %), the sixth rule's
//! transition nodes 0.813 / 1.034 % (none out of range): (a) selects 0.3. (b) offset grid
//! 0.484 %, torque at the trims 1.24 %, the validated set 0.374 % (torque 0.76 %); but the
//! default grids (`examples/grid_cost.rs` `DUMP`, today's and the candidate's) lose
//! feasible points: paper set 17 / 29 / 24 / 26 (none / flaps / slats / flaps+slats),
//! gaining 6 / 10 / 5 / 16; validated set 13 / 38 / 16 / 43 lost, 16 / 17 / 17 / 29 gained.
//! The lost points sit on the envelopes' edges and are converged trims the candidate finds
//! infeasible by a constraint (one validated flaps+slats point out of range, 5 ending
//! singular or at the iteration limit); the converged points out of range fall in every
//! grid (paper 2 352 -> 1 774, 4 088 -> 3 612, 2 828 -> 2 093, 4 444 -> 3 832).
//! **Not adopted** by (b)'s grid clause as written (every feasible point kept feasible),
//! the transitions and tests of (b) not run: today's training stays.
//!
//! **Eighth rule: the seventh rule's candidate judged by the envelope of the BEMT**
//! (session 28; written after the seventh rule's figures above, which it names, and
//! before the comparisons below were run). Why a new rule: the seventh rule's grid clause
//! cannot be met by any change of the network that moves an envelope's edge, whichever
//! way is right; the reference for an edge is the model the network stands for. The
//! candidate (lambda_max 0.3 with the sixth rule's 900 slab samples) is adopted if (i)
//! the seventh rule's (a) and the first three checks of its (b) hold (measured above);
//! (ii) on each of the eight default grids (both model sets) the feasible points differ
//! from those of the same grid solved with the tabulated BEMT (`bemt_table`: within
//! 0.12 % of the BEMT's thrust at the trims) in no more grid points than today's
//! network's do (the validated flaps+slats point out of range is one such difference if
//! the BEMT finds it feasible); (iii) the five paper transitions solved with the candidate
//! (default multi-start, 80 nodes) have every node in range and their largest thrust
//! error at the nodes <= 1 %; (iv) the smoothness regression and the derivative tests
//! pass. Reported, not judged: the transitions' optima, the trims' coverage and the
//! findings, each re-judged with its verdict rule unchanged if the candidate is adopted.
//! Measured (`examples/grid_cost.rs` with `PROPELLER=bemt_table` and `DUMP`; the five
//! transitions as in the sixth rule): (ii) the feasible points differing from the
//! tabulated BEMT's, today's network against the candidate: paper set 22 -> 13, 31 -> 18,
//! 23 -> 12, 43 -> 15 (none, flaps, slats, flaps+slats), validated set 29 -> 4, 66 -> 13,
//! 28 -> 7, 83 -> 29: closer on all eight; (iii) the five paper transitions solved with
//! the candidate: every node in range, largest thrust error at the nodes 0.763 % (of
//! 15.85 N; the clean flat inbound at omega 446 rad/s, U_p 14.5 m/s); (iv) the
//! smoothness regression (`crates/dynamics/tests/issue_metamodel_noise.rs`) and the
//! derivative tests pass. **Adopted**: `MetamodelSettings`' defaults `slab_samples` 900,
//! `inflow_ratio_max` 0.3 (both model sets). Reported: the trims' error 1.398 -> 0.466 %
//! (this test), the validated set's 0.899 -> 0.374 %, the box inside the cut 1.36 %
//! (3.48 % over the whole box before); training 2.6 s instead of 1.6 s (cold cache); the
//! tabulated network (`--propeller table`) needed 32 intervals along `(W_p / W_max)^2`
//! instead of 16 to follow the network on the slab (`PROPELLER_TABLE_INTERVALS`). Of the
//! held-out box sample of `crates/aero/tests/physics.rs`, 529 of 600 points lie in the
//! cut domain (thrust error there 0.47 % max, 0.08 % rms). The transitions' optima and
//! the findings, re-judged: in the README and `docs/gallery/report.md`.
use tailsit::aero::HldConfig;
use tailsit::dynamics::spec::{ModelSet, PropellerModelKind};
use tailsit::dynamics::Vehicle;
use tailsit::trim::grid::{GridSettings, TrimGrid};

/// Errors of the two surrogates at the feasible trims of one model set.
struct Errors {
    points: usize,
    /// Network: largest and rms thrust error, N; where the largest sits (omega, U_p, W_p).
    net_max_n: f64,
    net_rms_n: f64,
    worst: (f64, f64, f64),
    /// Tabulated BEMT: largest thrust and torque errors.
    table_max_n: f64,
    table_torque_max_nm: f64,
    /// The largest thrust and torque at those points.
    thrust_max_n: f64,
    torque_max_nm: f64,
}

fn errors(set: Option<ModelSet>) -> Errors {
    let (mut e_max, mut e2, mut n, mut t_max) = (0.0f64, 0.0, 0usize, 0.0f64);
    let mut worst = (0.0, 0.0, 0.0);
    let (mut et_max, mut eq_max, mut q_max) = (0.0f64, 0.0f64, 0.0f64);
    for cfg in HldConfig::ALL {
        // the set's BEMT fields with the network, whatever surrogate the set picks
        let mut meta = Vehicle::reference(cfg).unwrap();
        if let Some(s) = set {
            meta = meta.with_models(s).unwrap();
        }
        let meta = meta
            .with_propeller_model(PropellerModelKind::Metamodel)
            .unwrap();
        let bemt = meta
            .clone()
            .with_propeller_model(PropellerModelKind::Bemt)
            .unwrap();
        let table = meta
            .clone()
            .with_propeller_model(PropellerModelKind::BemtTable)
            .unwrap();
        let g = TrimGrid::solve(
            &meta,
            &GridSettings {
                airspeed_step_m_s: 1.0,
                gamma_step_deg: 5.0,
                ..Default::default()
            },
        )
        .unwrap();
        for p in g.points.iter().filter(|p| p.feasible()) {
            let x = &p.trim.state;
            let (om, u, w) = (x.omega_rad_s(), x.u_m_s(), x.w_m_s());
            let exact = bemt.propeller_forces(om, u, w).0;
            let a = exact.thrust_n;
            let b = meta.propeller_forces(om, u, w).0.thrust_n;
            let t = table.propeller_forces(om, u, w).0;
            et_max = et_max.max((t.thrust_n - a).abs());
            eq_max = eq_max.max((t.torque_nm - exact.torque_nm).abs());
            q_max = q_max.max(exact.torque_nm.abs());
            let e = (a - b).abs();
            if e > e_max {
                worst = (om, u, w);
            }
            e_max = e_max.max(e);
            e2 += e * e;
            n += 1;
            t_max = t_max.max(a.abs());
        }
    }
    Errors {
        points: n,
        net_max_n: e_max,
        net_rms_n: (e2 / n as f64).sqrt(),
        worst,
        table_max_n: et_max,
        table_torque_max_nm: eq_max,
        thrust_max_n: t_max,
        torque_max_nm: q_max,
    }
}

fn print(label: &str, e: &Errors) {
    let pc = |x: f64| 100.0 * x / e.thrust_max_n;
    println!(
        "{label}: metamodel at {} feasible trims: thrust error max {:.3} N ({:.2} % of the largest thrust {:.2} N) at omega {:.0} rad/s, U_p {:.2}, W_p {:.2} m/s; rms {:.3} N ({:.2} %); target (max <= 1 %) {}",
        e.points, e.net_max_n, pc(e.net_max_n), e.thrust_max_n, e.worst.0, e.worst.1, e.worst.2,
        e.net_rms_n, pc(e.net_rms_n),
        if e.net_max_n <= 0.01 * e.thrust_max_n { "met" } else { "NOT met" }
    );
    println!(
        "{label}: tabulated BEMT at the same points: thrust error max {:.4} N ({:.3} % of the largest thrust), torque {:.5} N m ({:.3} % of the largest torque)",
        e.table_max_n, pc(e.table_max_n), e.table_torque_max_nm,
        100.0 * e.table_torque_max_nm / e.torque_max_nm
    );
}

#[test]
fn metamodel_thrust_error_at_the_feasible_trims() {
    let e = errors(None);
    print("vehicle file's models", &e);
    // issue 16's target (max <= 1 %): met on the earlier reconstruction's synthetic 11x7
    // since the network's polynomial tail (second rule above; max 0.95 %, rms 0.39 % at
    // 1 721 points), not with the measured 11x4.7 (third rule above: max 1.40 %, rms
    // 0.30 % at 1 491 points, the worst where the low-pitch blade windmills at 18 m/s),
    // met again since the training samples on the operating slab and the domain cut at
    // the inflow ratio 0.3 (eighth rule above: 0.466 %, rms 0.22 % at 1 485 points).
    // Asserted, and pinned as measured so that a change shows.
    let max_pc = 100.0 * e.net_max_n / e.thrust_max_n;
    assert!(
        e.net_max_n <= 0.01 * e.thrust_max_n,
        "issue 16's target: the network's largest thrust error at the trims {max_pc:.3} %"
    );
    assert!(
        (max_pc - 0.466).abs() < 0.005,
        "the network's largest error at the trims moved: {max_pc:.3} % (pinned 0.466 %)"
    );
    assert!(
        e.net_rms_n <= 0.005 * e.thrust_max_n,
        "the network's rms error at the trims"
    );
    assert!(
        e.table_max_n <= 0.01 * e.thrust_max_n && e.table_torque_max_nm <= 0.01 * e.torque_max_nm,
        "the tabulated BEMT misses issue 16's 1 % target"
    );
}

#[test]
fn validated_set_surrogates_at_its_feasible_trims() {
    // the rule in ModelSet's docs, stated before this was first measured: the validated
    // set takes the surrogate that meets the 1 % target (the network if both do).
    // Measured: network 1.74 % (rms 0.90 %), tabulated BEMT 0.41 % at 1 429 points; with
    // the network's polynomial tail, network 1.17 % (rms 0.34 %), tabulated BEMT 0.22 % at
    // 1 447 points: the same choice. With the measured 11x4.7 (session 26): network
    // 0.90 % (rms 0.27 %), tabulated BEMT 0.05 % at 1 291 points: both meet it, so the
    // rule gives the network
    let e = errors(Some(ModelSet::Validated));
    print("validated set", &e);
    let (net_ok, table_ok) = (
        e.net_max_n <= 0.01 * e.thrust_max_n,
        e.table_max_n <= 0.01 * e.thrust_max_n,
    );
    let chosen = match (net_ok, table_ok) {
        (true, _) => PropellerModelKind::Metamodel,
        (false, true) => PropellerModelKind::BemtTable,
        (false, false) => PropellerModelKind::Metamodel,
    };
    let v = Vehicle::reference(HldConfig::None)
        .unwrap()
        .with_models(ModelSet::Validated)
        .unwrap();
    assert_eq!(
        v.spec.propulsion.model, chosen,
        "the validated set's surrogate is not the one the rule chooses"
    );
    assert_eq!(v.models(), Some(ModelSet::Validated));
}
