"""The Python module `stride` as a user meets it: scenarios, runs, the simulation and the C++
controllers driven from Python, run folders and logs. Run by ctest with PYTHONPATH=<build>/python
and STRIDE_EXE=<the stride executable>."""

import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

import stride

STRIDE_EXE = os.environ["STRIDE_EXE"]


class ScenarioTest(unittest.TestCase):
    def test_overrides_are_applied_and_named_in_errors(self):
        sc = stride.load_scenario("rigid_walk", {"scenario.duration_s": 3, "scenario.seed": 7})
        self.assertEqual(sc.name, "rigid_walk")
        self.assertEqual(sc.seed, 7)
        self.assertAlmostEqual(sc.duration_s, 3.0)
        self.assertIn("duration_s: 3", sc.config_yaml)
        same = stride.load_scenario("rigid_walk", ["scenario.duration_s=3", "scenario.seed=7"])
        self.assertEqual(same.config_yaml, sc.config_yaml)
        with self.assertRaises(stride.ConfigError) as e:
            stride.load_scenario("rigid_walk", {"controller.hlip.z0_mm": 0.3})
        self.assertIn("controller.hlip.z0_mm", str(e.exception))
        with self.assertRaises(stride.ConfigError) as e:
            stride.load_scenario("no_such_scenario")
        self.assertIn("no_such_scenario", str(e.exception))
        with self.assertRaises(ValueError):
            stride.load_scenario("rigid_walk", ["scenario.seed"])  # no '='

    def test_controller_types_name_the_registry(self):
        self.assertIn("hlip", stride.controller_types())
        self.assertIn("raibert", stride.controller_types())


class RunTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="stride-py-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_same_seed_gives_the_run_stride_sim_gives(self):
        cli_dir = os.path.join(self.tmp, "cli")
        py_dir = os.path.join(self.tmp, "py")
        subprocess.run([STRIDE_EXE, "sim", "rigid_walk", "--set", "scenario.duration_s=3",
                        "--set", "scenario.seed=4", "--out", cli_dir], check=True,
                       stdout=subprocess.DEVNULL)
        sc = stride.load_scenario("rigid_walk", {"scenario.duration_s": 3, "scenario.seed": 4})
        summary = stride.run(sc, out=py_dir)
        with open(os.path.join(cli_dir, "cycles.csv"), "rb") as a, \
                open(os.path.join(py_dir, "cycles.csv"), "rb") as b:
            self.assertEqual(a.read(), b.read(), "cycles.csv differs from stride sim's")
        cli = stride.read_run(cli_dir).summary
        for key in ("outcome", "mean_velocity_mps", "steps", "velocity_error_mps"):
            self.assertEqual(summary[key], cli[key], key)
        self.assertEqual(summary["outcome"], "walked")

    def test_a_loop_in_python_is_the_loop_stride_sim_runs(self):
        sc = stride.load_scenario("rigid_walk", {"scenario.duration_s": 3})
        stride.run(sc, out=self.tmp)
        cycles = stride.read_run(self.tmp).cycles()
        sim, ctrl = stride.Simulation(sc), stride.Controller(sc)
        obs = sim.read()
        ctrl.reset(obs)
        q = []
        for _ in range(len(cycles["time_s"])):
            q.append(obs.joint_position_rad.copy())
            sim.write(ctrl.update(obs))
            obs = sim.read()
        q = np.array(q)
        self.assertEqual(ctrl.state().walk_state, stride.WalkState.WALKING)
        for j, name in enumerate(stride.JOINT_NAMES):
            logged = cycles[f"q_{name}_rad"]
            # cycles.csv prints a fixed number of digits
            np.testing.assert_allclose(q[:, j], logged, atol=2e-6, err_msg=name)

    def test_read_log_reads_what_the_run_logged(self):
        sc = stride.load_scenario("rigid_walk", {"scenario.duration_s": 1})
        stride.run(sc, out=self.tmp)
        run = stride.read_run(self.tmp)
        self.assertTrue(run.finished)
        log = run.log(["/joint_states"])
        self.assertEqual(list(log), ["/joint_states"])
        js = log["/joint_states"]
        n = len(run.cycles()["time_s"])
        self.assertEqual(len(js["log_time_s"]), n)
        with self.assertRaises(KeyError) as e:
            run.log(["/no/such/topic"])
        self.assertIn("/joint_states", str(e.exception))

    def test_a_cut_run_reads_without_a_summary(self):
        sc = stride.load_scenario("rigid_walk", {"scenario.duration_s": 1})
        stride.run(sc, out=self.tmp)
        os.remove(os.path.join(self.tmp, "summary.json"))
        with open(os.path.join(self.tmp, "cycles.csv"), "a") as f:
            f.write("1.0,2")  # the half line a killed writer leaves
        run = stride.read_run(self.tmp)
        self.assertFalse(run.finished)
        self.assertEqual(len(run.cycles()["time_s"]), 1000)
        with self.assertRaises(FileNotFoundError):
            stride.read_run(os.path.join(self.tmp, "nothing"))

    def test_the_run_folder_scenario_runs_again(self):
        sc = stride.load_scenario("rigid_walk", {"scenario.duration_s": 1})
        first = stride.run(sc)
        again = stride.run(stride.read_run(self._folder(sc)).scenario())
        self.assertEqual(first["mean_velocity_mps"], again["mean_velocity_mps"])

    def _folder(self, sc):
        stride.run(sc, out=self.tmp)
        return self.tmp


class ArrayTest(unittest.TestCase):
    def test_arrays_are_views_of_the_struct(self):
        obs = stride.Observation()
        v = obs.joint_position_rad
        v[2] = 0.25
        self.assertEqual(obs.joint_position_rad[2], 0.25)  # no copy
        cmd = stride.JointCommand()
        cmd.q_des_rad = [0.1, 0.2, 0.3, 0.4]
        np.testing.assert_array_equal(cmd.q_des_rad, [0.1, 0.2, 0.3, 0.4])
        with self.assertRaises(ValueError):
            cmd.kp_Nm_per_rad = [1.0, 2.0]
        del obs
        self.assertEqual(v[2], 0.25)  # the view keeps its owner alive


if __name__ == "__main__":
    unittest.main()
