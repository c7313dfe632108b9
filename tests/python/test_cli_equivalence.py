"""The Python module gives the CLI's results: the same files for the same case, and in-memory
arrays equal to the CLI's CSV files after formatting (%.12g for the time series)."""

import csv
import json
import pathlib
import unittest

import numpy as np

import railflex
from support import RIGID, SLEEPER1, TRACK, WHEELSET, cli, scratch

# Fields of summary.json that measure the machine, not the result.
TIMINGS = {"wall_time_s"}
SOLVER_TIMINGS = {"wall_s", "cpu_s", "residual_s", "jacobian_s", "setup_s", "solve_s"}


def without_timings(summary):
    s = json.loads(json.dumps(summary))
    for k in TIMINGS:
        s.pop(k, None)
    for k in SOLVER_TIMINGS:
        s["solver"]["statistics"].pop(k, None)
    return s


def cells(values, digits):
    """Numbers as io/csv.hpp writes them: printf's %.{digits}g, NaN (no value) as an empty cell."""
    return ["" if np.isnan(v) else "%.*g" % (digits, v) for v in values]


def read_csv_text(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


class RunEquivalenceTest(unittest.TestCase):
    def check_case(self, case_file, overrides, t_end, in_memory_too=False):
        with scratch() as d:
            d = pathlib.Path(d)
            cli_set = [a for k, v in overrides.items() for a in ("--set", f"{k}={v}")]
            cli("run", case_file, *cli_set, "--t-end", t_end, "--out", d / "cli", "--quiet")
            case = railflex.load_case(case_file, set=overrides)
            result = railflex.run(case, t_end=t_end, out=d / "py")
            self.assertEqual(result.out, str(d / "py"))
            for name in ("timeseries.csv", "case.resolved.toml"):
                with self.subTest(name):
                    self.assertEqual((d / "py" / name).read_bytes(),
                                     (d / "cli" / name).read_bytes())
            summary = json.loads((d / "cli" / "summary.json").read_text())
            self.assertEqual(without_timings(result.summary), without_timings(summary))
            self.assertEqual(without_timings(json.loads((d / "py" / "summary.json").read_text())),
                             without_timings(summary))

            # The arrays, formatted as the CSV writes them, are the CLI's CSV text.
            rows = read_csv_text(d / "cli" / "timeseries.csv")
            self.assertEqual(rows[0], ["t", *result.channels])
            self.assertEqual(len(rows) - 1, len(result.t))
            for i, row in enumerate(rows[1:]):
                self.assertEqual(cells(result.data[i], 12), row, f"sample {i}")

            if in_memory_too:  # without an output directory: the same arrays
                again = railflex.run(case, t_end=t_end)
                np.testing.assert_array_equal(again.data, result.data)
                self.assertIsNone(again.out)

    def test_rigid_example_model4(self):
        self.check_case(RIGID, {"run.transient": 0.0}, 0.01)

    def test_paper_sleeper_case_model1(self):
        self.check_case(SLEEPER1, {"run.transient": 0.002}, 0.005, in_memory_too=True)


class AnalysesEquivalenceTest(unittest.TestCase):
    def test_modes_file(self):
        with scratch() as d:
            out = pathlib.Path(d) / "modes.json"
            cli("modes", "--wheelset", WHEELSET, "--fmax", 600, "--out", out)
            m = railflex.modes(WHEELSET, fmax=600)
            mine = pathlib.Path(d) / "py.json"
            m.write(mine)
            self.assertEqual(mine.read_text(), out.read_text())
            data = json.loads(out.read_text())
            self.assertEqual([x["frequency_hz"] for x in data["modes"]], list(m.frequency_hz))

    def test_contact_table(self):
        with scratch() as d:
            out = pathlib.Path(d) / "contact.csv"
            p = cli("contact", "--preset", "crh", "--y-from", -0.008, "--y-to", 0.008,
                    "--y-step", 0.001, "--out", out)
            s = railflex.contact(preset="crh", y_from=-0.008, y_to=0.008, y_step=0.001)
            rows = read_csv_text(out)
            self.assertEqual(rows[0], s.columns)
            for i, row in enumerate(rows[1:]):
                self.assertEqual(cells(s.table[i], 17), row, f"row {i}")
            # The printed summary is made of the same figures.
            self.assertIn("dr_min = %.6g m, dr_max = %.6g m" % (s.dr_min, s.dr_max), p.stdout)
            self.assertIn("equivalent_conicity_en15302 (A = 0.003 m) = %.6g"
                          % s.conicity["conicity"], p.stdout)

    def test_receptance_table(self):
        with scratch() as d:
            out = pathlib.Path(d) / "r.csv"
            cli("receptance", "--track", TRACK, "--f-from", 100, "--f-to", 1500, "--f-step", 200,
                "--out", out)
            r = railflex.receptance(TRACK, f_from=100, f_to=1500, f_step=200)
            rows = read_csv_text(out)
            self.assertEqual(rows[0], ["f_hz", "receptance_m_per_n", "phase_rad"])
            for i, row in enumerate(rows[1:]):
                self.assertEqual(cells((r.f[i], r.magnitude[i], r.phase[i]), 10), row, f"row {i}")


if __name__ == "__main__":
    unittest.main()
