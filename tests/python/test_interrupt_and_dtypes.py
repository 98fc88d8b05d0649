"""Non-numeric arrays raise InputError naming the argument, and long calls stop on Ctrl-C."""
import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import tailsit


@pytest.fixture(scope="module")
def vehicle():
    return tailsit.Vehicle.reference()


@pytest.mark.parametrize(
    "bad",
    [["a", "b"], np.array(["1.0", "x"]), {"k": 1}, None, object(), np.array([1 + 2j, 3j])],
    ids=["str-list", "str-array", "dict", "none", "object", "complex"],
)
def test_non_numeric_1d_arrays_raise_input_error(vehicle, vehicle_dir, bad):
    with pytest.raises(tailsit.InputError, match="omega_rad_s must be (a 1-D array of|real) numbers"):
        vehicle.propeller(bad, [0.0, 0.0], [0.0, 0.0])
    with pytest.raises(tailsit.InputError, match="alpha_deg must be (a 1-D array of|real) numbers"):
        tailsit.airfoil_coefficients(vehicle_dir / "airfoils/naca0012_re150k.csv", bad)


def test_non_numeric_2d_arrays_raise_input_error(vehicle):
    with pytest.raises(tailsit.InputError, match="states must be a 2-D array of numbers"):
        vehicle.forces([["a"] * 7], [[0.0, 6.0]])
    with pytest.raises(tailsit.InputError, match="controls must be a 2-D array of numbers"):
        vehicle.derivative(np.zeros((1, 7)), "fast")
    with pytest.raises(tailsit.InputError, match="states must be a 2-D array"):
        vehicle.forces(np.zeros(7), np.zeros((1, 2)))  # 1-D where 2-D is needed
    nlp = tailsit.TransitionNlp(vehicle, "outbound", nodes=6)
    with pytest.raises(tailsit.InputError, match="x must be a 1-D array of numbers"):
        nlp.objective(["x"] * nlp.n)
    with pytest.raises(tailsit.InputError, match="x must be a 1-D array of numbers"):
        nlp.constraints(None)


def run_and_interrupt(code, after_s):
    """Runs `code` in a fresh interpreter, sends SIGINT after `after_s`, returns its output."""
    prog = textwrap.dedent(
        f"""
        import os, signal, threading, time, tailsit
        # Python's own Ctrl-C handler, whatever the parent left: a shell that starts a job
        # in the background (no job control) starts it with SIGINT ignored, and Python
        # then installs no handler at all
        signal.signal(signal.SIGINT, signal.default_int_handler)
        v = tailsit.Vehicle.reference("slats")
        threading.Timer({after_s}, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        t0 = time.perf_counter()
        try:
            {code}
            print("FINISHED", time.perf_counter() - t0)
        except KeyboardInterrupt:
            print("INTERRUPTED", time.perf_counter() - t0)
        """
    )
    out = subprocess.run([sys.executable, "-c", prog], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    word, t = out.stdout.split()[-2:]
    return word, float(t)


@pytest.mark.skipif(os.name != "posix", reason="SIGINT delivery via os.kill")
def test_ctrl_c_interrupts_a_fine_trim_grid():
    # 361 301 points take ~10 s; the interrupt lands between rows
    word, t = run_and_interrupt("tailsit.trim_grid(v, v_step=0.05, gamma_step=0.2)", 1.0)
    assert word == "INTERRUPTED"
    assert t < 4.0, f"took {t:.1f} s to stop"


@pytest.mark.skipif(os.name != "posix", reason="SIGINT delivery via os.kill")
def test_ctrl_c_interrupts_a_transition():
    word, t = run_and_interrupt("tailsit.transition(v, 'inbound', nodes=160)", 1.0)
    assert word == "INTERRUPTED"
    assert t < 4.0, f"took {t:.1f} s to stop"


@pytest.mark.skipif(os.name != "posix", reason="SIGINT delivery via os.kill")
def test_ctrl_c_interrupts_a_long_simulation():
    code = "tailsit.simulate(v, [0, 0, 1.37, 0, 0, 0, 533], [0.0], [[0.03, 5.85]], duration_s=2000.0, log_every=1000)"
    word, t = run_and_interrupt(code, 1.0)
    assert word == "INTERRUPTED"
    assert t < 4.0, f"took {t:.1f} s to stop"
