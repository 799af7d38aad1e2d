"""Learning environments on the simulated STRIDE, with Gymnasium's documented ``Env`` contract.

``StrideWalk`` is one robot; ``VecStrideWalk`` steps ``num_envs`` of them in one C++ call. Both
run the same loop, controller and simulation as ``stride sim`` (``stride._stride._WalkEnvBatch``
over ``src/learn/walk_env.hpp``). docs/python.md documents the observation, the two action
levels, the reward and the termination; in short:

* observation: what the hardware measures (joint encoders and the motor controller's joint
  velocities, the pelvis IMU's pitch, pitch rate and acceleration, the boom speed, the two foot
  switches), the desired speed, and at the ``step_residual`` level the H-LIP's stance, step
  phase and its (p, v) estimate;
* action ``"step_residual"`` (2 values in [-1, 1]): added to the H-LIP's planned step length
  (x ``step_length_scale_m``, 0.05 m) and step duration (x ``step_time_scale_s``, 0.05 s);
  action ``"joint_targets"`` (4 values in [-1, 1]): joint targets around the H-LIP's standing
  posture (x ``joint_scale_rad``, 0.5 rad) with its PD gains;
* reward per step: the integral over the step's control periods of
  ``exp(-((v - v_des) / 0.1)^2)`` (v the simulation's true boom speed), so 1 per simulated
  second of perfect tracking, plus ``alive_reward_per_s`` (0) per second, minus
  ``fall_penalty`` (1) once when the robot falls;
* terminated: the robot collapsed (its pitch axis below ``sim.fall_height_m``) or the H-LIP
  latched its safe state; truncated: ``episode_s`` of simulated time.
"""

import numpy as np

from . import _stride
from .spaces import Box

_SEED_MAX = 2**31 - 1


def _episode_sets(episode_overrides, seed):
    """The episode's own overrides: ``episode_overrides(rng)`` with a generator seeded by the
    episode's seed (so an episode is reproducible from its seed alone), as (key, YAML) pairs."""
    if episode_overrides is None:
        return []
    from . import _yaml_value

    drawn = episode_overrides(np.random.default_rng([int(seed), 1]))
    if not isinstance(drawn, dict):
        raise TypeError("stride.envs: episode_overrides must return a dict of overrides")
    return [(str(k), _yaml_value(v)) for k, v in drawn.items()]


class _EnvBase:
    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def _make(self, scenario, overrides, action, ticks_per_step, episode_s, randomize, benchmark,
              options, count):
        from . import load_scenario

        if isinstance(scenario, _stride.Scenario):
            if overrides:
                raise ValueError("stride.envs: overrides need a scenario name or path")
            self.scenario = scenario
        else:
            self.scenario = load_scenario(scenario, overrides)
        self._batch = _stride._WalkEnvBatch(self.scenario, str(action), int(ticks_per_step),
                                            float(episode_s), bool(randomize),
                                            "" if benchmark is None else str(benchmark),
                                            dict(options), int(count))
        self.action_level = str(action)
        self.ticks_per_step = int(ticks_per_step)
        self.episode_s = float(episode_s)
        self.dt = self._batch.control_period_s * self.ticks_per_step
        self.observation_names = list(self._batch.observation_names)
        self._single_obs_space = Box(self._batch.observation_low, self._batch.observation_high,
                                     dtype=np.float64)
        na = self._batch.action_size
        self._single_act_space = Box(-np.ones(na), np.ones(na), dtype=np.float64)


class StrideWalk(_EnvBase):
    """One simulated STRIDE (see the module's docstring for the contract).

    ``scenario``: a name under config/scenarios/, a path, or a :class:`stride.Scenario`;
    ``overrides``: as :func:`stride.load_scenario`; ``randomize``: draw the robot model from the
    benchmark's randomized-model ranges (``benchmark``: its file, default
    config/benchmarks/stride.yaml) at every reset; ``options``: ``step_length_scale_m``,
    ``step_time_scale_s``, ``joint_scale_rad``, ``reward_speed_scale_mps``, ``fall_penalty``,
    ``alive_reward_per_s``;
    ``episode_overrides``: a function ``rng -> {key: value}`` called at every reset with a
    generator seeded by the episode's seed, whose overrides apply to that episode only (a push
    drawn per episode: ``{"sim.disturbances": "[{propeller: horizontal, ...}]"}``).
    """

    def __init__(self, scenario="rigid_walk", overrides=None, action="step_residual",
                 ticks_per_step=1, episode_s=20.0, randomize=False, benchmark=None,
                 render_mode=None, episode_overrides=None, **options):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"stride.envs: render_mode {render_mode!r}: expected None or "
                             f"'rgb_array'")
        self._make(scenario, overrides, action, ticks_per_step, episode_s, randomize, benchmark,
                   options, 1)
        self.render_mode = render_mode
        self.episode_overrides = episode_overrides
        self.observation_space = self._single_obs_space
        self.action_space = self._single_act_space
        self.spec = None
        self._np_random = None
        self._obs = np.zeros(self.observation_space.shape, dtype=np.float64)
        self._act = np.zeros(self.action_space.shape, dtype=np.float64)
        self._reward = np.zeros(1, dtype=np.float64)
        self._term = np.zeros(1, dtype=np.uint8)
        self._trunc = np.zeros(1, dtype=np.uint8)
        self._needs_reset = True
        self._renderer = None

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random = np.random.default_rng()
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random = value

    @property
    def unwrapped(self):
        return self

    def reset(self, *, seed=None, options=None):
        """A new episode. With ``seed``, the simulation runs ``scenario.seed = seed`` (the run
        ``stride sim --set scenario.seed=SEED`` makes) and the environment's generator is
        re-seeded; without, the episode's seed is drawn from that generator."""
        if options:
            raise ValueError(f"stride.envs: reset options {sorted(options)}: none are defined")
        if seed is not None:
            seed = int(seed)
            if seed < 0:
                raise ValueError(f"stride.envs: seed {seed}: expected >= 0")
            self._np_random = np.random.default_rng(seed)
            episode_seed = seed
        else:
            episode_seed = int(self.np_random.integers(0, _SEED_MAX))
        self._batch.reset_one(0, episode_seed, self._obs,
                              _episode_sets(self.episode_overrides, episode_seed))
        self._needs_reset = False
        self.episode_seed = episode_seed
        return self._obs.copy(), {"seed": episode_seed, "draws": self._batch.draws(0),
                                  "time_s": self._batch.time_s(0)}

    def step(self, action):
        if self._needs_reset:
            raise RuntimeError("stride.envs: step() before reset() or after the episode ended")
        a = np.asarray(action, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(f"stride.envs: action of shape {a.shape}, expected "
                             f"{self.action_space.shape}")
        self._act[:] = a
        self._batch.step(self._act, self._obs, self._reward, self._term, self._trunc)
        terminated, truncated = bool(self._term[0]), bool(self._trunc[0])
        info = {"time_s": self._batch.time_s(0)}
        if terminated or truncated:
            self._needs_reset = True
            info["controller_state"] = self._batch.controller_state(0)
        return self._obs.copy(), float(self._reward[0]), terminated, truncated, info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            self._renderer = _stride._Renderer()
        return self._renderer.frame(self._batch, 0)

    def diagnostics(self):
        """The simulation's ground truth now (for analysis, never an observation)."""
        return self._batch.diagnostics(0)

    def close(self):
        self._renderer = None


class VecStrideWalk(_EnvBase):
    """``num_envs`` simulated robots stepped together (Gymnasium's vector API, version 0.29
    semantics): ``reset(seed=s)`` seeds environment i with s + i; an environment whose episode
    ends is reset within the same ``step()``, its last observation and info in
    ``infos["final_observation"]`` / ``infos["final_info"]`` (masks ``"_final_observation"``).
    ``copy=False`` returns the environment's own buffers (valid until the next call);
    ``episode_overrides`` as for :class:`StrideWalk`."""

    def __init__(self, num_envs=8, scenario="rigid_walk", overrides=None,
                 action="step_residual", ticks_per_step=1, episode_s=20.0, randomize=False,
                 benchmark=None, copy=True, episode_overrides=None, **options):
        self._make(scenario, overrides, action, ticks_per_step, episode_s, randomize, benchmark,
                   options, num_envs)
        self.num_envs = int(num_envs)
        self.copy = bool(copy)
        self.episode_overrides = episode_overrides
        self.single_observation_space = self._single_obs_space
        self.single_action_space = self._single_act_space
        n = self.num_envs
        so, sa = self.single_observation_space, self.single_action_space
        self.observation_space = Box(np.broadcast_to(so.low, (n,) + so.shape),
                                     np.broadcast_to(so.high, (n,) + so.shape), dtype=np.float64)
        self.action_space = Box(-np.ones((n,) + sa.shape), np.ones((n,) + sa.shape),
                                dtype=np.float64)
        self._obs = np.zeros((n,) + so.shape, dtype=np.float64)
        self._rewards = np.zeros(n, dtype=np.float64)
        self._term = np.zeros(n, dtype=np.uint8)
        self._trunc = np.zeros(n, dtype=np.uint8)
        self._rngs = [np.random.default_rng() for _ in range(n)]
        self._started = False

    def reset(self, *, seed=None, options=None):
        if options:
            raise ValueError(f"stride.envs: reset options {sorted(options)}: none are defined")
        n = self.num_envs
        if seed is None:
            seeds = [int(r.integers(0, _SEED_MAX)) for r in self._rngs]
        elif isinstance(seed, (list, tuple)):
            if len(seed) != n:
                raise ValueError(f"stride.envs: {len(seed)} seeds for {n} environments")
            seeds = [int(s) for s in seed]
        else:
            seeds = [int(seed) + i for i in range(n)]
        if seed is not None:
            self._rngs = [np.random.default_rng(s) for s in seeds]
        if self.episode_overrides is None:
            self._batch.reset_all(seeds, self._obs)
        else:
            for i, s in enumerate(seeds):
                self._batch.reset_one(i, s, self._obs[i], _episode_sets(self.episode_overrides, s))
        self._started = True
        return (self._obs.copy() if self.copy else self._obs), {"seed": np.array(seeds)}

    def step(self, actions):
        if not self._started:
            raise RuntimeError("stride.envs: step() before reset()")
        a = np.ascontiguousarray(actions, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(f"stride.envs: actions of shape {a.shape}, expected "
                             f"{self.action_space.shape}")
        self._batch.step(a, self._obs, self._rewards, self._term, self._trunc)
        terminated = self._term.astype(bool)
        truncated = self._trunc.astype(bool)
        infos = {}
        ended = np.flatnonzero(terminated | truncated)
        if ended.size:
            final_obs = np.empty(self.num_envs, dtype=object)
            final_info = np.empty(self.num_envs, dtype=object)
            for i in ended:
                final_obs[i] = self._obs[i].copy()
                final_info[i] = {"controller_state": self._batch.controller_state(int(i))}
                seed = int(self._rngs[i].integers(0, _SEED_MAX))
                self._batch.reset_one(int(i), seed, self._obs[i],
                                      _episode_sets(self.episode_overrides, seed))
            mask = np.zeros(self.num_envs, dtype=bool)
            mask[ended] = True
            infos = {"final_observation": final_obs, "_final_observation": mask,
                     "final_info": final_info, "_final_info": mask}
        obs = self._obs.copy() if self.copy else self._obs
        rewards = self._rewards.copy() if self.copy else self._rewards
        return obs, rewards, terminated, truncated, infos

    def close(self):
        pass
