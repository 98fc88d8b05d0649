//! Repeated transition solves give bit-identical results (no hidden state, no
//! thread-dependent ordering).
use tailsit::aero::HldConfig;
use tailsit::dynamics::Vehicle;
use tailsit::transition::{solve_transition, SqpSettings, TransitionSettings};

#[test]
fn transition_solves_are_bit_identical_across_runs() {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let s = TransitionSettings {
        nodes: 20,
        ..Default::default()
    };
    let a = solve_transition(&v, s, SqpSettings::default(), &mut |_| {}).unwrap();
    let b = solve_transition(&v, s, SqpSettings::default(), &mut |_| {}).unwrap();
    let v2 = Vehicle::reference(HldConfig::None).unwrap();
    let c = solve_transition(&v2, s, SqpSettings::default(), &mut |_| {}).unwrap();
    assert_eq!(a.iterations, b.iterations);
    let bits = |r: &tailsit::transition::TransitionResult| {
        r.x.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(
        bits(&a),
        bits(&c),
        "a freshly loaded vehicle (metamodel retrained) gives the same solution"
    );
}

#[test]
fn transition_is_bit_identical_on_1_and_2_threads() {
    // element Hessians, shooting constraints and their Jacobian run on rayon's pool
    let v = Vehicle::reference(HldConfig::Slats).unwrap();
    let s = TransitionSettings {
        nodes: 20,
        direction: tailsit::transition::Direction::Outbound,
        ..Default::default()
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| solve_transition(&v, s, SqpSettings::default(), &mut |_| {}).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert!(a.status.success(), "{}", a.status);
    assert_eq!(a.iterations, b.iterations);
    let bits = |r: &tailsit::transition::TransitionResult| {
        r.x.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b), "1 and 2 threads differ");
}
