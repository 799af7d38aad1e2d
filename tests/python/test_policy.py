"""Deploying a policy: a policy file exported from Python runs in `controller.type: hlip_policy`
(C++, no Python) with the actions the Python evaluator gives, applied when the environment
applied them in training."""

import csv
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

import stride
import stride.envs
import stride.policy

STRIDE_EXE = os.environ["STRIDE_EXE"]
SCENARIOS = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "config",
                                         "scenarios"))


def random_policy(path, seed, scale=1.0, ticks=10):
    rng = np.random.default_rng(seed)
    n = len(stride.policy.observation_names())
    layers = [(rng.normal(0, scale / np.sqrt(n), (32, n)), rng.normal(0, 0.1, 32), "tanh"),
              (rng.normal(0, scale / np.sqrt(32), (32, 32)), rng.normal(0, 0.1, 32), "relu"),
              (rng.normal(0, 0.3 / np.sqrt(32), (2, 32)), np.zeros(2), "tanh")]
    mean = rng.normal(0, 0.1, n)
    std = rng.uniform(0.5, 2.0, n)
    stride.policy.export_mlp(path, layers, mean, std, ticks_per_step=ticks)


def policy_scenario(tmp, policy_file):
    path = os.path.join(tmp, "policy_walk.yaml")
    with open(path, "w") as f:
        f.write(f"include: {SCENARIOS}/rigid_walk.yaml\n"
                f"scenario: {{name: policy_walk}}\n"
                f"controller: {{type: hlip_policy, policy_file: {policy_file}}}\n")
    return path


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class PolicyTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="stride-policy-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_the_cpp_evaluator_gives_the_python_actions(self):
        path = os.path.join(self.tmp, "p.json")
        random_policy(path, seed=3, scale=3.0)
        py, cpp = stride.policy.MlpPolicy(path), stride._stride.MlpPolicy(path)
        env = stride.envs.StrideWalk(ticks_per_step=10, episode_s=4.0)
        obs, _ = env.reset(seed=2)
        logged = [obs]
        while True:
            obs, _, term, trunc, _ = env.step(cpp.act(obs))
            logged.append(obs)
            if term or trunc:
                break
        logged = np.array(logged)
        a_py, a_cpp = py.act(logged), cpp.act(logged)
        self.assertGreater(np.abs(a_py).max(), 0.1, "a policy that does nothing tests little")
        self.assertLessEqual(np.abs(a_py - a_cpp).max(), 1e-6)

    def test_hlip_policy_in_stride_sim_is_the_environment_episode(self):
        path = os.path.join(self.tmp, "p.json")
        random_policy(path, seed=5)
        scenario = policy_scenario(self.tmp, path)
        out = os.path.join(self.tmp, "run")
        r = subprocess.run([STRIDE_EXE, "sim", scenario, "--set", "scenario.duration_s=4",
                            "--set", "scenario.seed=3", "--out", out], capture_output=True,
                           text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        logged = rows(os.path.join(out, "cycles.csv"))
        # The same policy through the environment (C++ evaluator, so the same bits): the same
        # steps, tick for tick.
        cpp = stride._stride.MlpPolicy(path)
        env = stride.envs.StrideWalk(ticks_per_step=10, episode_s=4.0)
        obs, _ = env.reset(seed=3)
        i_pitch = env.observation_names.index("pelvis_pitch_rad")
        pitch = [obs[i_pitch]]  # at t = 0, 10, 20, ... ms
        while True:
            obs, _, term, trunc, _ = env.step(cpp.act(obs))
            if term or trunc:
                break
            pitch.append(obs[i_pitch])
        sim = stride.read_run(out).cycles()
        np.testing.assert_allclose(pitch, sim["pitch_rad"][::10], atol=2e-6)
        self.assertGreater(len({row["step_length_m"] for row in logged}), 100)
        # ... and the residual made a different walk from the plain H-LIP's.
        ref = os.path.join(self.tmp, "ref")
        subprocess.run([STRIDE_EXE, "sim", "rigid_walk", "--set", "scenario.duration_s=4",
                        "--set", "scenario.seed=3", "--out", ref], check=True,
                       stdout=subprocess.DEVNULL)
        plain = stride.read_run(ref).cycles()
        self.assertGreater(np.abs(plain["pitch_rad"] - sim["pitch_rad"]).max(), 1e-3)

    def test_a_zero_policy_walks_as_the_hlip(self):
        n = len(stride.policy.observation_names())
        path = os.path.join(self.tmp, "zero.json")
        stride.policy.export_mlp(path, [(np.zeros((8, n)), np.zeros(8), "tanh"),
                                        (np.zeros((2, 8)), np.zeros(2), "linear")],
                                 np.zeros(n), np.ones(n), ticks_per_step=1)
        out, ref = os.path.join(self.tmp, "run"), os.path.join(self.tmp, "ref")
        subprocess.run([STRIDE_EXE, "sim", policy_scenario(self.tmp, path), "--set",
                        "scenario.duration_s=4", "--out", out], check=True,
                       stdout=subprocess.DEVNULL)
        subprocess.run([STRIDE_EXE, "sim", "rigid_walk", "--set", "scenario.duration_s=4",
                        "--out", ref], check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "cycles.csv"), "rb") as a, \
                open(os.path.join(ref, "cycles.csv"), "rb") as b:
            self.assertEqual(a.read(), b.read())

    def test_bad_policy_files_are_refused_naming_the_file(self):
        n = len(stride.policy.observation_names())
        bad = os.path.join(self.tmp, "bad.json")
        with open(bad, "w") as f:
            f.write('{"format": "stride-mlp-1", "observation": [], "layers": []}')
        missing = os.path.join(self.tmp, "missing.json")
        for path, message in ((bad, "bad.json"), (missing, "cannot open")):
            r = subprocess.run([STRIDE_EXE, "sim", policy_scenario(self.tmp, path), "--out",
                                os.path.join(self.tmp, "x")], capture_output=True, text=True)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("controller.policy_file", r.stderr)
            self.assertIn(message, r.stderr)
        with self.assertRaises(ValueError):
            stride.policy.export_mlp(bad, [(np.zeros((3, n)), np.zeros(3), "tanh")],
                                     np.zeros(n), np.ones(n))  # 3 outputs, not 2


if __name__ == "__main__":
    unittest.main()
