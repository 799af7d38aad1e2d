"""The training example, quick: a few PPO iterations (seeded, deterministic) raise the
deterministic policy's return on fixed evaluation episodes, and the exported policy runs in the
C++ loop (controller.type hlip_policy) through `stride sim`."""

import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

STRIDE_EXE = os.environ["STRIDE_EXE"]
SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TRAINER = os.path.join(SOURCE, "examples", "learning", "train_residual.py")


class TrainTest(unittest.TestCase):
    def test_quick_training_raises_the_return_and_deploys(self):
        try:
            import torch  # noqa: F401
        except ImportError:
            self.skipTest("python3-torch is not installed")
        out = tempfile.mkdtemp(prefix="stride-train-")
        try:
            r = subprocess.run([sys.executable, TRAINER, "--out", out, "--iterations", "12",
                                "--envs", "8", "--steps", "64", "--eval-every", "4",
                                "--eval-episodes", "8", "--seed", "1"],
                               capture_output=True, text=True, env=os.environ)
            self.assertEqual(r.returncode, 0, r.stderr[-2000:])
            with open(os.path.join(out, "progress.csv"), newline="") as f:
                rows = [row for row in csv.DictReader(f) if row["eval_return_mean"] != ""]
            first, best = float(rows[0]["eval_return_mean"]), max(
                float(row["eval_return_mean"]) for row in rows[1:])
            self.assertGreater(best, first, rows)
            with open(os.path.join(out, "result.json")) as f:
                result = json.load(f)
            self.assertAlmostEqual(result["best_eval_return"], best, places=9)
            scenario = os.path.join(out, "walk.yaml")
            with open(scenario, "w") as f:
                f.write(f"include: {SOURCE}/config/scenarios/rigid_walk.yaml\n"
                        f"controller: {{type: hlip_policy, "
                        f"policy_file: {os.path.join(out, 'policy.json')}}}\n")
            r = subprocess.run([STRIDE_EXE, "sim", scenario, "--set", "scenario.duration_s=5",
                                "--out", os.path.join(out, "run")], capture_output=True,
                               text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
        finally:
            shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
