"""The railflex Python module: cases, runs, errors, the GIL and Ctrl-C (docs/library.md)."""

import json
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time
import unittest

import numpy as np

import railflex
from support import RIGID, SOURCE, TRACK, WHEELSET, cli, cli_error, scratch

# The rigid example with rigid wheelsets and no start transient, for runs shorter than 0.2 s.
SHORT = {"wheelset.model": 1, "run.transient": 0.0}


class CaseTest(unittest.TestCase):
    def test_resolved_case_is_the_clis(self):
        case = railflex.load_case(RIGID, set={**SHORT, "run.t_end": 0.05})
        expected = cli("run", RIGID, "--set", "wheelset.model=1", "--set", "run.transient=0.0",
                       "--set", "run.t_end=0.05", "--resolve").stdout
        self.assertEqual(case.resolved(), expected)
        self.assertEqual(case.t_end, 0.05)
        self.assertEqual(case.solver, "ida")
        self.assertAlmostEqual(case.speed, 83.33333333333333, places=12)

    def test_overrides_of_every_python_type(self):
        case = railflex.load_case(RIGID, set={"track.kind": "rigid", "wheelset.modes": [1, 2],
                                              "wheelset.spin": False, "run.t_end": 0.3,
                                              "solver.max_order": 4})
        text = case.resolved()
        self.assertIn("modes = [1, 2]", text)
        self.assertIn("spin = false", text)
        self.assertIn("max_order = 4", text)
        # The CLI's notation is accepted too.
        self.assertEqual(railflex.load_case(RIGID, set=["run.t_end=0.3"]).t_end, 0.3)

    def test_bad_input_raises_input_error_with_the_clis_message(self):
        cases = [({"run.speed": -1}, ["--set", "run.speed=-1"]),
                 ({"run.sped": 80.0}, ["--set", "run.sped=80.0"]),
                 ({"contact.creep": "magic"}, ["--set", 'contact.creep="magic"'])]
        for py_set, cli_set in cases:
            with self.subTest(py_set):
                with self.assertRaises(railflex.InputError) as ctx:
                    railflex.load_case(RIGID, set=py_set)
                self.assertIsInstance(ctx.exception, ValueError)
                self.assertEqual(str(ctx.exception), cli_error("run", RIGID, *cli_set, "--check"))
        with self.assertRaises(railflex.InputError):
            railflex.load_case(SOURCE / "cases/paper/no-such-case.toml")
        with self.assertRaises(TypeError):
            railflex.load_case(RIGID, set={"run.t_end": object()})


class RunTest(unittest.TestCase):
    def test_run_in_memory(self):
        result = railflex.run(railflex.load_case(RIGID, set=SHORT), t_end=0.02)
        self.assertIsNone(result.out)
        n = len(result.t)
        self.assertEqual(n, 201)  # 0.02 s at 10 kHz, both ends
        self.assertEqual(result.t[0], result.summary["t0_s"])
        self.assertEqual(result.units["w1l_normal_force"], "N")
        self.assertEqual(sorted(result.channels), sorted(result.summary["channels"]))
        f = result.channels["w1l_normal_force"]
        self.assertTrue(f.flags["C_CONTIGUOUS"])
        # The summary's statistics are of the same samples (after the transient; none here).
        s = result.summary["channels"]["w1l_normal_force"]
        self.assertEqual(s["max"], float(np.nanmax(f[result.t >= result.summary["t0_s"] +
                                                    result.summary["transient_s"]])))
        self.assertEqual(result.summary["format"], "railflex-run-summary")
        self.assertTrue(repr(result).startswith(f"Result({len(result.channels)} channels, 201 "
                                                "samples"))
        try:
            import pandas  # noqa: F401 (optional: python3-pandas)
        except ImportError:
            return
        df = result.to_pandas()
        self.assertEqual(df.shape, (201, len(result.channels)))
        np.testing.assert_array_equal(df["w1l_normal_force"].to_numpy(), f)

    def test_solver_option_and_failure(self):
        with self.assertRaises(railflex.InputError):
            railflex.run(railflex.load_case(RIGID, set=SHORT), t_end=0.01, solver="euler")
        # An explicit fixed step far beyond the stability limit of the wheel on its Hertz contact
        # (omega h ~ 9): the CLI's exit 3, a SolverError.
        with scratch() as d:
            case = railflex.load_case(RIGID, set={**SHORT, "solver.name": "rk4",
                                                  "solver.step": 1e-2, "run.sample_rate": 50.0})
            with self.assertRaises(railflex.SolverError) as ctx:
                railflex.run(case, t_end=0.5, solver="rk4", out=d)
            self.assertTrue(str(ctx.exception).startswith("solver failure at t = "))
            self.assertEqual(ctx.exception.result.summary["format"], "railflex-run-failure")
            self.assertTrue((pathlib.Path(d) / "failure.json").exists())

    def test_gil_is_released_during_a_run(self):
        case = railflex.load_case(RIGID, set=SHORT)
        done = []
        thread = threading.Thread(target=lambda: done.append(railflex.run(case, t_end=0.3)))
        thread.start()
        ticks = 0
        while thread.is_alive():
            ticks += 1
            time.sleep(0.001)
        thread.join()
        self.assertEqual(len(done), 1)
        # A run of ~0.5 s holding the GIL would leave this thread no tick while it runs.
        self.assertGreater(ticks, 20)

    def test_ctrl_c_stops_a_run_cleanly(self):
        with scratch() as d:
            script = (
                "import sys, time, railflex\n"
                f"case = railflex.load_case({str(RIGID)!r}, set={{'wheelset.model': 1, "
                "'track.length': 3000.0, 'run.sample_rate': 100.0, 'run.transient': 0.0})\n"
                "print('running', flush=True)\n"
                "t0 = time.monotonic()\n"
                "try:\n"
                f"    railflex.run(case, t_end=30.0, out={d!r})\n"
                "except KeyboardInterrupt:\n"
                "    print(f'interrupted after {time.monotonic() - t0:.2f} s', flush=True)\n"
                "    sys.exit(7)\n")
            p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                                 text=True, env=os.environ)
            self.assertEqual(p.stdout.readline().strip(), "running")
            time.sleep(1.5)
            sent = time.monotonic()
            p.send_signal(signal.SIGINT)
            out, _ = p.communicate(timeout=30)
            self.assertEqual(p.returncode, 7, out)
            self.assertLess(time.monotonic() - sent, 2.0)  # stops at the next step, not at t_end
            failure = json.loads((pathlib.Path(d) / "failure.json").read_text())
            self.assertEqual(failure["status"], "interrupted")
            self.assertEqual(failure["signal"], "INT")
            self.assertTrue((pathlib.Path(d) / "timeseries.csv.partial").exists())
            self.assertFalse((pathlib.Path(d) / "timeseries.csv").exists())


class AnalysesTest(unittest.TestCase):
    def test_modes(self):
        m = railflex.modes(WHEELSET, fmax=600)
        # The CRH380A modes of docs/flexible-wheelset.md: bending 1 near 117 Hz (Zhong et al.
        # 2016), within the 2 % the FE model is tuned to (README table: 115.2 Hz).
        bending = [f for f, k in zip(m.frequency_hz, m.kind) if k == "bending"]
        self.assertLess(abs(bending[0] - 117.0) / 117.0, 0.02)
        self.assertEqual(m.rim_left.shape, (len(m.frequency_hz), 6))
        self.assertEqual(m.bearing_right.shape, (len(m.frequency_hz), 3))
        self.assertTrue(np.all(np.diff(m.frequency_hz) >= 0))
        with self.assertRaises(railflex.InputError) as ctx:
            railflex.modes(WHEELSET, fmax=-1)
        self.assertEqual(
            str(ctx.exception),
            "--fmax -1: expected a frequency in (0, 20000] Hz (as wheelset.fe.modes.fmax_hz)")

    def test_contact_and_receptance_errors(self):
        with self.assertRaises(railflex.InputError) as ctx:
            railflex.contact(y_step=0)
        self.assertEqual(str(ctx.exception), cli_error("contact", "--y-step", "0"))
        with self.assertRaises(railflex.InputError) as ctx:
            railflex.receptance(TRACK, at="quarter")
        self.assertEqual(str(ctx.exception),
                         cli_error("receptance", "--track", TRACK, "--at", "quarter"))
        with self.assertRaises(railflex.InputError):
            railflex.receptance(TRACK, set={"pad.kz": -6.5e7})

    def test_schema(self):
        s = railflex.schema()
        self.assertEqual(s, json.loads(cli("schema").stdout))
        with self.assertRaises(railflex.InputError):
            railflex.schema("bogie")


if __name__ == "__main__":
    unittest.main()
