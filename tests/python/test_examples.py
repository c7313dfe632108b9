"""The examples run, and the README shows them as they are (README, "Use it from C++/Python").
The C++ example is built and run against the installed package by the ctest test "package: ..."."""

import os
import re
import subprocess
import sys
import unittest

from support import SOURCE, scratch


def readme_block(path):
    """The fenced code block the README marks with <!-- example: PATH -->."""
    text = (SOURCE / "README.md").read_text()
    m = re.search(r"<!-- example: " + re.escape(path) + r" -->\n```[a-z+]*\n(.*?)```\n", text,
                  re.S)
    if not m:
        raise AssertionError(f"README.md: no code block marked <!-- example: {path} -->")
    return m.group(1)


class ReadmeTest(unittest.TestCase):
    def test_readme_shows_the_example_files(self):
        for path in ("examples/python/sleeper_spectra.py", "examples/cpp/main.cpp",
                     "examples/cpp/CMakeLists.txt"):
            with self.subTest(path):
                self.assertEqual(readme_block(path), (SOURCE / path).read_text())


class PythonExampleTest(unittest.TestCase):
    def test_sleeper_spectra(self):
        with scratch() as d:
            png = os.path.join(d, "spectra.png")
            p = subprocess.run([sys.executable, "examples/python/sleeper_spectra.py", "0.07", png],
                               cwd=SOURCE, capture_output=True, text=True, env=os.environ)
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        lines = re.findall(r"Model (\d): strongest line ([\d.]+) Hz \(V/0.6 m = ([\d.]+) Hz\)",
                           p.stdout)
        self.assertEqual([m for m, _, _ in lines], ["1", "4"], p.stdout)
        for _, line, sleeper in lines:
            # The sleeper-passing line V/0.6 m dominates both models (README; Zhong et al. 2016
            # read 138 Hz); within one bin of the 0.05 s analysed (20 Hz).
            self.assertLessEqual(abs(float(line) - float(sleeper)), 20.0)


if __name__ == "__main__":
    unittest.main()
