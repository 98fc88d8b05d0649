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
