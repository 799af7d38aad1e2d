"""stride.envs against the rules Gymnasium's environment checker applies (Gymnasium itself is not
packaged for Debian 12): spaces contain the observations, dtypes are stable, a seed determines
the episode, terminated and truncated mean what they say, and the vectorized form's autoreset.
"""

import os
import shutil
import tempfile
import unittest

import numpy as np

import stride
import stride.envs
from stride.spaces import Box


def rollout(env, seed, steps, action_seed=0):
    obs, info = env.reset(seed=seed)
    env.action_space.seed(action_seed)
    out = [obs]
    rewards = []
    for _ in range(steps):
        obs, r, term, trunc, _ = env.step(env.action_space.sample())
        out.append(obs)
        rewards.append(r)
        if term or trunc:
            break
    return np.array(out), np.array(rewards)


class ConformanceTest(unittest.TestCase):
    def test_the_readme_line(self):
        e = stride.envs.StrideWalk()
        e.reset(seed=1)
        e.step(e.action_space.sample())

    def test_spaces_contain_every_observation_with_a_stable_dtype(self):
        for action in ("step_residual", "joint_targets"):
            env = stride.envs.StrideWalk(action=action, ticks_per_step=10, episode_s=3.0)
            self.assertIsInstance(env.observation_space, Box)
            self.assertEqual(env.observation_space.shape, (len(env.observation_names),))
            obs, info = env.reset(seed=3)
            self.assertIsInstance(info, dict)
            self.assertTrue(env.observation_space.contains(obs), action)
            self.assertEqual(obs.dtype, env.observation_space.dtype)
            for _ in range(300):
                a = env.action_space.sample()
                self.assertTrue(env.action_space.contains(a))
                obs, r, term, trunc, info = env.step(a)
                self.assertIsInstance(r, float)
                self.assertIsInstance(term, bool)
                self.assertIsInstance(trunc, bool)
                self.assertIsInstance(info, dict)
                self.assertEqual(obs.dtype, np.float64)
                self.assertTrue(env.observation_space.contains(obs),
                                f"{action}: {obs} outside the space")
                if term or trunc:
                    break

    def test_the_same_seed_gives_the_same_episode(self):
        env = stride.envs.StrideWalk(ticks_per_step=5)
        o1, r1 = rollout(env, seed=11, steps=400)
        o2, r2 = rollout(env, seed=11, steps=400)
        np.testing.assert_array_equal(o1, o2)
        np.testing.assert_array_equal(r1, r2)
        o3, _ = rollout(env, seed=12, steps=400)
        self.assertFalse(np.array_equal(o1, o3), "another seed, the same episode")
        # reset() without a seed continues the seeded generator: the same sequence again.
        env.reset(seed=5)
        a = [env.reset()[1]["seed"] for _ in range(3)]
        env.reset(seed=5)
        b = [env.reset()[1]["seed"] for _ in range(3)]
        self.assertEqual(a, b)

    def test_zero_residual_is_the_run_stride_sim_makes(self):
        tmp = tempfile.mkdtemp(prefix="stride-env-")
        try:
            sc = stride.load_scenario("rigid_walk", {"scenario.duration_s": 3, "scenario.seed": 2})
            stride.run(sc, out=tmp)
            cycles = stride.read_run(tmp).cycles()
            env = stride.envs.StrideWalk(sc, episode_s=3.0)
            obs, _ = env.reset(seed=2)
            pitch = [obs[env.observation_names.index("pelvis_pitch_rad")]]
            while True:
                obs, _, term, trunc, _ = env.step(np.zeros(2))
                if term or trunc:
                    break
                pitch.append(obs[env.observation_names.index("pelvis_pitch_rad")])
            self.assertTrue(trunc)
            np.testing.assert_allclose(pitch, cycles["pitch_rad"], atol=2e-6)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_truncated_at_the_episode_end_terminated_at_a_fall(self):
        env = stride.envs.StrideWalk(ticks_per_step=100, episode_s=2.0)
        env.reset(seed=1)
        steps = 0
        while True:
            _, _, term, trunc, info = env.step(np.zeros(2))
            steps += 1
            if term or trunc:
                break
        self.assertEqual((term, trunc, steps), (False, True, 20))
        self.assertAlmostEqual(info["time_s"], 2.0, places=6)
        with self.assertRaises(RuntimeError):
            env.step(np.zeros(2))
        # Knees folded hard while standing: the robot sits down on its boom and falls.
        fold = stride.envs.StrideWalk(action="joint_targets", ticks_per_step=50, episode_s=20.0)
        fold.reset(seed=1)
        total = 0.0
        for _ in range(400):
            _, r, term, trunc, _ = fold.step(np.array([1.0, -1.0, 1.0, -1.0]))
            total += r
            if term or trunc:
                break
        self.assertTrue(term, "folding the legs did not end the episode")
        self.assertFalse(trunc)
        self.assertLess(total, 20.0)

    def test_bad_actions_and_arguments_say_what_is_wrong(self):
        env = stride.envs.StrideWalk()
        env.reset(seed=1)
        with self.assertRaises(ValueError) as e:
            env.step(np.array([np.nan, 0.0]))
        self.assertIn("not finite", str(e.exception))
        with self.assertRaises(ValueError):
            env.step(np.zeros(3))
        with self.assertRaises(ValueError) as e:
            stride.envs.StrideWalk(action="torques")
        self.assertIn("joint_targets", str(e.exception))
        with self.assertRaises(ValueError) as e:
            stride.envs.StrideWalk(step_length_scale=0.1)
        self.assertIn("step_length_scale_m", str(e.exception))
        with self.assertRaises(ValueError) as e:
            stride.envs.StrideWalk("raibert_walk")
        self.assertIn("hlip", str(e.exception))

    def test_the_residual_changes_the_steps_as_documented(self):
        def walk(action):
            env = stride.envs.StrideWalk(ticks_per_step=100, episode_s=8.0)
            env.reset(seed=1)
            while True:
                _, _, term, trunc, info = env.step(np.array(action))
                if term or trunc:
                    break
            self.assertFalse(term, action)
            return env.diagnostics()["base_x_m"], info["controller_state"]["steps"]

        # A step placed further ahead than the H-LIP's brakes the pendulum (and the next steps'
        # feedback answers it), so a constant +0.02 m residual walks slower, -0.02 m faster.
        x0, n0 = walk([0.0, 0.0])
        x_long, _ = walk([0.4, 0.0])
        x_short, _ = walk([-0.4, 0.0])
        _, n_slow = walk([0.0, 0.6])  # steps 0.03 s longer
        self.assertLess(x_long, x0 - 0.3)
        self.assertGreater(x_short, x0 + 0.3)
        self.assertLess(n_slow, n0)

    def test_randomize_draws_the_benchmark_robots_by_seed(self):
        env = stride.envs.StrideWalk(randomize=True, ticks_per_step=10)
        _, a = env.reset(seed=1)
        _, b = env.reset(seed=2)
        _, c = env.reset(seed=1)
        self.assertIn("motor_constant_scale", a["draws"])
        self.assertEqual(a["draws"], c["draws"])
        self.assertNotEqual(a["draws"], b["draws"])
        for k, v in a["draws"].items():
            if k == "motor_constant_scale":
                self.assertTrue(0.9 <= v <= 1.1, (k, v))

    def test_episode_overrides_are_drawn_per_episode_from_its_seed(self):
        def push(rng):
            start = float(rng.uniform(1.0, 1.5))
            return {"sim.disturbances": f"[{{propeller: horizontal, type: step, "
                                        f"start_s: {start:.4f}, magnitude_N: 3}}]"}

        env = stride.envs.StrideWalk(ticks_per_step=100, episode_s=2.0, episode_overrides=push)

        def pushes(seed):
            env.reset(seed=seed)
            forces = []
            while True:
                _, _, term, trunc, _ = env.step(np.zeros(2))
                forces.append(env.diagnostics()["push_force_N"][0])
                if term or trunc:
                    return forces

        a, b, c = pushes(1), pushes(2), pushes(1)
        self.assertEqual(a, c)
        self.assertNotEqual(a, b)
        self.assertAlmostEqual(max(a), 3.0, places=1)
        self.assertEqual(a[0], 0.0)
        with self.assertRaises(TypeError):
            stride.envs.StrideWalk(episode_overrides=lambda rng: 3).reset(seed=1)

    def test_render_gives_an_rgb_frame(self):
        env = stride.envs.StrideWalk(render_mode="rgb_array")
        env.reset(seed=1)
        frame = env.render()
        self.assertEqual(frame.dtype, np.uint8)
        self.assertEqual(frame.ndim, 3)
        self.assertEqual(frame.shape[2], 3)
        self.assertGreater(frame.std(), 5.0)  # a picture, not a blank
        self.assertIsNone(stride.envs.StrideWalk().render())


class VectorTest(unittest.TestCase):
    def test_batch_rows_are_the_single_environments(self):
        vec = stride.envs.VecStrideWalk(num_envs=3, ticks_per_step=10, episode_s=1.0)
        obs, info = vec.reset(seed=20)
        self.assertEqual(obs.shape, (3, len(vec.observation_names)))
        self.assertTrue(vec.observation_space.contains(obs))
        single = stride.envs.StrideWalk(ticks_per_step=10, episode_s=1.0)
        o1, _ = single.reset(seed=21)
        np.testing.assert_array_equal(obs[1], o1)
        actions = np.zeros((3, 2))
        actions[1] = [0.3, -0.2]
        for _ in range(20):
            obs, rew, term, trunc, infos = vec.step(actions)
            o1, r1, _, _, _ = single.step(actions[1])
            np.testing.assert_array_equal(obs[1], o1)
            self.assertEqual(rew[1], r1)

    def test_autoreset_keeps_the_final_observation(self):
        vec = stride.envs.VecStrideWalk(num_envs=2, ticks_per_step=100, episode_s=0.5)
        vec.reset(seed=1)
        for k in range(5):
            obs, _, term, trunc, infos = vec.step(np.zeros((2, 2)))
        self.assertTrue(trunc.all())
        self.assertFalse(term.any())
        self.assertTrue(infos["_final_observation"].all())
        final = infos["final_observation"][0]
        self.assertAlmostEqual(final[env_index(vec, "velocity_desired_mps")], 0.2)
        # The new episodes started: their first observation, at time 0, is what obs holds.
        self.assertFalse(np.array_equal(obs[0], final))
        obs2, _, term2, trunc2, infos2 = vec.step(np.zeros((2, 2)))
        self.assertFalse(trunc2.any())
        self.assertEqual(infos2, {})


def env_index(env, name):
    return env.observation_names.index(name)


if __name__ == "__main__":
    unittest.main()
