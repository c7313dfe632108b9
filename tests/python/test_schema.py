"""`railflex schema`: every shipped case and part file validates against the JSON Schema, and a
case with a wrong type, an out-of-range value, an unknown choice or an unknown key does not
(Debian's python3-jsonschema, Python 3.11's tomllib)."""

import copy
import json
import tomllib
import unittest

import jsonschema

from support import RIGID, SOURCE, cli


def schema(kind="case"):
    s = json.loads(cli("schema", "--kind", kind).stdout)
    jsonschema.Draft7Validator.check_schema(s)
    return jsonschema.Draft7Validator(s)


def load(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


# Part files by kind (cases/geometry/*.toml is not a case-key file: docs/contact-geometry.md).
PARTS = {"vehicle": "cases/vehicles/*.toml", "irregularity": "cases/irregularities/*.toml",
         "track": "cases/tracks/*.toml", "rail": "cases/tracks/rails/*.toml",
         "wheelset": "cases/wheelsets/*.toml"}


class ShippedFilesTest(unittest.TestCase):
    def test_run_cases_validate(self):
        v = schema()
        files = sorted(SOURCE.glob("cases/paper/*.toml")) + sorted(SOURCE.glob("cases/examples/*.toml"))
        self.assertGreaterEqual(len(files), 13)
        for f in files:
            with self.subTest(f.name):
                errors = [e.message for e in v.iter_errors(load(f))]
                self.assertEqual(errors, [])

    def test_resolved_case_validates(self):
        # Every default written out, presets inline, data files with their sha256.
        resolved = tomllib.loads(cli("run", SOURCE / "cases/paper/sleeper-300-model4.toml",
                                     "--resolve").stdout)
        self.assertEqual([e.message for e in schema().iter_errors(resolved)], [])

    def test_part_files_validate(self):
        for kind, pattern in PARTS.items():
            v = schema(kind)
            files = sorted(SOURCE.glob(pattern))
            self.assertTrue(files, pattern)
            for f in files:
                with self.subTest(f"{kind}: {f.name}"):
                    self.assertEqual([e.message for e in v.iter_errors(load(f))], [])


class BadCasesTest(unittest.TestCase):
    """Each edit of a valid case must make it invalid: the schema can fail."""

    def setUp(self):
        self.v = schema()
        self.case = load(RIGID)
        self.assertTrue(self.v.is_valid(self.case))

    def invalid(self, edit):
        c = copy.deepcopy(self.case)
        edit(c)
        return not self.v.is_valid(c)

    def test_wrong_types(self):
        self.assertTrue(self.invalid(lambda c: c["run"].update(speed="fast")))
        self.assertTrue(self.invalid(lambda c: c["solver"].update(max_order=2.5)))
        self.assertTrue(self.invalid(lambda c: c["wheelset"].update(spin="yes")))
        self.assertTrue(self.invalid(lambda c: c["wheelset"].update(modes=[1, "two"])))
        self.assertTrue(self.invalid(lambda c: c["irregularity"]["irr1"].update(amplitude="big")))

    def test_out_of_range(self):
        self.assertTrue(self.invalid(lambda c: c["run"].update(speed=-1.0)))
        self.assertTrue(self.invalid(lambda c: c["run"].update(speed=0.0)))  # > 0, open
        self.assertTrue(self.invalid(lambda c: c["contact"].update(friction=0)))
        self.assertTrue(self.invalid(lambda c: c["wheelset"].update(model=5)))
        self.assertTrue(self.invalid(lambda c: c["solver"].update(rtol=-1e-6)))
        self.assertTrue(self.invalid(lambda c: c["wheelset"].update(modes=[0])))  # each >= 1

    def test_unknown_choice_and_key(self):
        self.assertTrue(self.invalid(lambda c: c["contact"].update(creep="magic")))
        self.assertTrue(self.invalid(lambda c: c["run"].update(sped=80.0)))
        self.assertTrue(self.invalid(lambda c: c.update(runn={})))
        self.assertTrue(self.invalid(lambda c: c["irregularity"]["irr1"].update(wavelenght=1.0)))

    def test_required(self):
        self.assertTrue(self.invalid(lambda c: c["run"].pop("t_end")))
        self.assertTrue(self.invalid(lambda c: c.pop("vehicle")))

    def test_nested_tables(self):
        v = schema("wheelset")
        w = load(SOURCE / "cases/wheelsets/crh380a.toml")
        self.assertTrue(v.is_valid(w))
        w["axle"]["segments"][0]["radius"] = -0.1
        self.assertFalse(v.is_valid(w))


if __name__ == "__main__":
    unittest.main()
