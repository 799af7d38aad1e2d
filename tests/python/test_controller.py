"""`controller.type: python`: a Python class in the C++ loop, through `stride sim` (the tool
loads the interpreter) and through the module (inside a Python process)."""

import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
import unittest

import stride

STRIDE_EXE = os.environ["STRIDE_EXE"]

FAILING = textwrap.dedent('''
    import stride

    class Explodes:
        def __init__(self, context):
            self.ticks = 0
        def reset(self, obs):
            pass
        def update(self, obs):
            self.ticks += 1
            if self.ticks > 100:
                raise RuntimeError("policy exploded")
            return stride.JointCommand()

    class ReturnsANumber(Explodes):
        def update(self, obs):
            return 3

    class NoUpdate:
        def __init__(self, context):
            pass
        def reset(self, obs):
            pass
''')


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class PythonControllerTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="stride-pyctl-")
        with open(os.path.join(self.tmp, "failing.py"), "w") as f:
            f.write(FAILING)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def sim(self, *args):
        return subprocess.run([STRIDE_EXE, "sim", *args], capture_output=True, text=True)

    def test_python_walk_through_stride_sim_walks_as_rigid_walk(self):
        py, cpp = os.path.join(self.tmp, "py"), os.path.join(self.tmp, "cpp")
        r = self.sim("python_walk", "--set", "scenario.duration_s=6", "--out", py)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("walked", r.stdout)
        self.sim("rigid_walk", "--set", "scenario.duration_s=6", "--out", cpp)
        a, b = rows(os.path.join(py, "cycles.csv")), rows(os.path.join(cpp, "cycles.csv"))
        self.assertEqual(len(a), 6000)
        self.assertEqual(len(a), len(b))
        # The Python class sees every observation and returns every command: the walk is the
        # C++ one to the last digit (it has no H-LIP telemetry columns of its own).
        shared = [k for k in a[0] if k in b[0]]
        self.assertGreater(len(shared), 60)
        for x, y in zip(a, b):
            for k in shared:
                self.assertEqual(x[k], y[k], f"t = {x['time_s']}: {k}")
        with open(os.path.join(py, "summary.json")) as f:
            self.assertEqual(json.load(f)["outcome"], "walked")

    def test_an_exception_is_a_fault_named_on_stderr(self):
        out = os.path.join(self.tmp, "run")
        r = self.sim("python_walk", "--set", "controller.module=failing:Explodes", "--set",
                     f"controller.python_path=[{self.tmp}]", "--set", "scenario.duration_s=2",
                     "--out", out)
        self.assertEqual(r.returncode, 1)
        self.assertIn("failing:Explodes.update(): RuntimeError: policy exploded", r.stderr)
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        self.assertEqual(s["outcome"], "fault")
        self.assertIn("the controller failed at t = 0.100 s", s["outcome_reason"])
        # Up to then the class's commands (disabled, mode 0); from then on the safe state
        # (damping, mode 1) every cycle to the end, as the log's commands show.
        modes = stride.read_log(os.path.join(out, "log.mcap"),
                                ["/stride/joint_command"])["/stride/joint_command"]["mode"]
        self.assertTrue((modes[:100] == 0).all())
        self.assertGreater(len(modes), 200)
        self.assertTrue((modes[100:] == 1).all(), modes[95:110])

    def test_a_wrong_return_value_is_a_fault(self):
        r = self.sim("python_walk", "--set", "controller.module=failing:ReturnsANumber", "--set",
                     f"controller.python_path=[{self.tmp}]", "--set", "scenario.duration_s=1",
                     "--out", os.path.join(self.tmp, "run"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("did not return a stride.JointCommand", r.stderr)

    def test_bad_settings_fail_before_the_run_in_one_line(self):
        cases = [
            (["controller.module=nosuch:X"], "No module named 'nosuch'"),
            (["controller.module=failing"], "expected 'package.module:Class'"),
            (["controller.module=failing:NoUpdate", f"controller.python_path=[{self.tmp}]"],
             "has no update() method"),
            (["controller.python_path=[no_such_dir]"], "no_such_dir': no such directory"),
        ]
        for sets, message in cases:
            args = ["python_walk", "--out", os.path.join(self.tmp, "bad")]
            for s in sets:
                args += ["--set", s]
            r = self.sim(*args)
            self.assertEqual(r.returncode, 2, (sets, r.stderr))
            self.assertIn(message, r.stderr)
            self.assertIn("controller.", r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
            self.assertFalse(os.path.exists(os.path.join(self.tmp, "bad", "cycles.csv")))

    def test_inside_a_python_process_too(self):
        sc = stride.load_scenario("python_walk", {"scenario.duration_s": 3})
        s = stride.run(sc)
        ref = stride.run(stride.load_scenario("rigid_walk", {"scenario.duration_s": 3}))
        self.assertEqual(s["outcome"], "walked")
        self.assertEqual(s["mean_velocity_mps"], ref["mean_velocity_mps"])


if __name__ == "__main__":
    unittest.main()
