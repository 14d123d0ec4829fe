"""Ctrl-C while C++ runs: KeyboardInterrupt in Python, temporaries removed, Python's
handlers back; and the GIL released meanwhile. Each case runs in a child
interpreter that sends itself SIGINT, so pytest's own process is not signalled."""

import os
import subprocess
import sys
import textwrap
import threading
import time

import usvbench

PRELUDE = textwrap.dedent("""
    import json, os, signal, sys, threading, time
    import usvbench
    def sigint_after(seconds):
        def go():
            time.sleep(seconds)
            os.kill(os.getpid(), signal.SIGINT)
        threading.Thread(target=go, daemon=True).start()
    path = usvbench.data_path("scenarios/paper_straight.json")
    LONG = ["simulation.t_final=1e5", "simulation.output_interval=100"]
""")


def child(body, timeout=120, tmpdir=None):
    env = dict(os.environ)
    if tmpdir:
        env["TMPDIR"] = str(tmpdir)  # where usvbench.montecarlo writes a dict's temporary file
    p = subprocess.run([sys.executable, "-c", PRELUDE + textwrap.dedent(body)], capture_output=True, text=True,
                       timeout=timeout, env=env)
    return p.returncode, p.stdout, p.stderr


def test_ctrl_c_stops_simulate_with_keyboard_interrupt_and_restores_the_handlers():
    rc, out, err = child("""
        sigint_after(1.0)
        t0 = time.monotonic()
        try:
            usvbench.simulate(path, set=LONG)
            print("not interrupted")
        except KeyboardInterrupt:
            print("KeyboardInterrupt after", round(time.monotonic() - t0, 1))
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
        r = usvbench.simulate(path, set=["simulation.t_final=0.5"])  # the flag was cleared
        print("again", r.status["steps"])
    """)
    assert rc == 0, err
    assert "KeyboardInterrupt after" in out and "again 500" in out, out
    assert float(out.split("after")[1].split()[0]) < 10  # the run loop checks every 256 steps


TERM_AFTER_1S = """
    def term():
        time.sleep(1.0)
        os.kill(os.getpid(), signal.SIGTERM)
    threading.Thread(target=term, daemon=True).start()
"""


def test_sigterm_stops_the_run_then_gets_pythons_action():
    # Python's default for SIGTERM: the process ends by the signal, once the run has stopped.
    rc, out, err = child(textwrap.dedent(TERM_AFTER_1S) + textwrap.dedent("""
        usvbench.simulate(path, set=LONG)
        print("not reached")
    """))
    assert rc == -15 and "not reached" not in out, (rc, out, err)
    # A handler of the program's own gets it instead.
    rc, out, err = child(textwrap.dedent(TERM_AFTER_1S) + textwrap.dedent("""
        signal.signal(signal.SIGTERM, lambda s, f: sys.exit(7))
        try:
            usvbench.simulate(path, set=LONG)
        finally:
            print("unwound", flush=True)
    """))
    assert rc == 7 and "unwound" in out, (rc, out, err)


def test_ctrl_c_stops_a_python_controller_run():
    rc, out, err = child("""
        class Idle:
            state_size = 0
            def compute(self, t, x, ref, d_hat, xc):
                return 0.0, 0.0
        sigint_after(1.0)
        try:
            usvbench.simulate(path, set=LONG, controller=Idle())
        except KeyboardInterrupt:
            print("stopped")
    """)
    assert rc == 0 and "stopped" in out, out + err


def test_ctrl_c_stops_montecarlo_and_removes_the_temporaries(tmp_path):
    (tmp_path / "tmp").mkdir()
    rc, out, err = child(f"""
        sw = json.load(open(usvbench.data_path("sweeps/paper_straight_mc.json")))
        sw["runs"] = 20000
        # Short tasks: the sweep checks the flag between tasks, well within the 2 s grace on a busy machine.
        base = json.load(open(usvbench.data_path("scenarios/paper_straight.json")))
        base["simulation"]["t_final"] = 2
        sw["base"] = base
        sigint_after(2.0)
        try:
            usvbench.montecarlo(sw, {str(tmp_path / "mc")!r}, threads=1, figures=False)
        except KeyboardInterrupt:
            print("stopped")
    """, tmpdir=tmp_path / "tmp")
    assert rc == 0 and "stopped" in out, out + err
    left = os.listdir(tmp_path / "mc") if (tmp_path / "mc").exists() else []
    assert not [n for n in left if ".tmp" in n], left  # ".NAME.tmpPID": the staged files
    assert os.listdir(tmp_path / "tmp") == []  # the sweep dict's temporary file


def test_the_gil_is_released_while_cpp_runs():
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    th = threading.Thread(target=count)
    t0 = time.monotonic()
    th.start()
    try:
        usvbench.simulate(usvbench.data_path("scenarios/paper_straight.json"),
                          set=["simulation.t_final=1500", "simulation.output_interval=1"])
    finally:
        t1 = time.monotonic()
        done.set()
        th.join()
    during = [t for t in ticks if t0 + 0.05 < t < t1 - 0.05]
    # The counting thread ran all along: at least one tick per 50 ms of the run.
    assert t1 - t0 > 0.2 and len(during) >= (t1 - t0 - 0.1) / 0.05, (len(during), t1 - t0)
