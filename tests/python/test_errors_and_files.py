"""Every error class is raised by a real bad input; MCAP from Python reads back."""
import numpy as np
import pytest

import tailsit


def test_error_hierarchy():
    for cls in (tailsit.VehicleFileError, tailsit.InputError, tailsit.SolverError):
        assert issubclass(cls, tailsit.TailsitError)


def test_vehicle_file_error(tmp_path):
    with pytest.raises(tailsit.VehicleFileError, match="no_such.toml"):
        tailsit.Vehicle.load(tmp_path / "no_such.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[mass]\nmass_kg = -2.0\n")
    with pytest.raises(tailsit.VehicleFileError, match="bad.toml"):
        tailsit.Vehicle.load(bad)


def test_input_errors():
    v = tailsit.Vehicle.reference()
    with pytest.raises(tailsit.InputError, match="unknown high-lift"):
        tailsit.Vehicle.reference("fowler")
    with pytest.raises(tailsit.InputError, match="shape"):
        v.forces(np.zeros((3, 6)), np.zeros((3, 2)))
    with pytest.raises(tailsit.InputError, match="not finite"):
        v.propeller(np.array([np.nan]), np.array([0.0]), np.array([0.0]))
    with pytest.raises(tailsit.InputError, match="steps must be positive"):
        tailsit.trim_grid(v, v_step=0.0)
    # a thread count far beyond any machine's cores is refused before a thread starts
    # (a pool of 100 000 workers took minutes to fail and ignored SIGTERM meanwhile)
    for grid in (tailsit.trim_grid, tailsit.stability_grid):
        with pytest.raises(tailsit.InputError, match="threads 100000 must be"):
            grid(v, threads=100_000)
    with pytest.raises(tailsit.InputError, match="threads 5000 must be"):
        tailsit.study.rows_of("", ".", [], threads=5000)
    # integer arrays and lists are converted to float64; wrong shapes are refused
    s_int = np.array([[10, 1, 0, 0, 0, 0, 500]] * 3, dtype=np.int64)
    c = np.array([[0.0, 6.0]] * 3)
    assert np.array_equal(v.forces(s_int, c)["thrust_n"], v.forces(s_int.astype(float), c)["thrust_n"])
    assert v.derivative([[10, 1, 0, 0, 0, 0, 500]], [[0, 6]]).shape == (1, 7)
    with pytest.raises(tailsit.InputError, match="shape"):
        v.derivative(np.zeros((2, 7)), np.zeros((3, 2)))


def test_solver_error():
    v = tailsit.Vehicle.reference()
    hover = np.array([0.0, 0.0, 1.37, 0.0, 0.0, 0.0, 534.0])
    # a throttle schedule that makes the simulation blow up is refused with the state
    with pytest.raises(tailsit.InputError):
        tailsit.simulate(v, hover, np.array([0.0, 0.0]), np.array([[0.0, 6.0], [0.0, 6.0]]))
    with pytest.raises(tailsit.SolverError, match="non-finite"):
        tailsit.simulate(v, np.array([0.0, 0.0, 1.37, 0.0, 0.0, 0.0, 1e308]), np.array([0.0]), np.array([[0.0, 6.0]]), duration_s=0.1)


def test_mcap_from_python_reads_back(tmp_path):
    mcap_reader = pytest.importorskip("mcap.reader")
    v = tailsit.Vehicle.reference()
    p = tmp_path / "hover.mcap"
    hover = np.array([0.0, 0.0, 1.3757, 0.0, 0.0, 0.0, 534.0])
    r = tailsit.simulate(v, hover, np.array([0.0]), np.array([[0.0277, 5.877]]), duration_s=1.0, step_s=0.01, log_every=1, mcap=p)
    assert len(r["time_s"]) == 101
    with open(p, "rb") as f:
        reader = mcap_reader.make_reader(f)
        summary = reader.get_summary()
        topics = {c.topic for c in summary.channels.values()}
        assert {"/state", "/controls", "/forces", "/diagnostics", "/pose"} <= topics
        n = sum(1 for _ in reader.iter_messages(topics=["/pose"]))
    assert n == 101
