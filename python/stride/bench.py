"""Throughput of the vectorized environment, for ``stride bench`` (which runs this module and
reports its numbers beside the C++ closed loop's, measured in the same run).

    /usr/bin/python3 -m stride.bench --scenario rigid_walk --seconds 5 --repetitions 3 --envs 8

One environment step is one control period (``ticks_per_step=1``) at the step-residual level
with a zero residual, so each step runs exactly one cycle of the loop ``stride sim`` runs, plus
the Python call. Timed: ``step()`` calls only, after a warm-up of 2 simulated seconds (the start,
standing and the weight shift) that is not counted; episodes are long enough not to end inside
a window. Prints one JSON object: steps per second summed over the environments (one thread,
so per core), the median over the repetitions and each repetition's value.
"""

import argparse
import json
import sys
import time

import numpy as np


def measure(scenario, seconds, repetitions, envs, warmup_s=2.0):
    from . import envs as stride_envs

    episode_s = warmup_s + seconds * (repetitions + 1) + 1.0
    vec = stride_envs.VecStrideWalk(num_envs=envs, scenario=scenario, ticks_per_step=1,
                                    episode_s=episode_s, copy=False)
    vec.reset(seed=1)
    actions = np.zeros(vec.action_space.shape)
    period = vec.dt
    for _ in range(int(round(warmup_s / period))):
        vec.step(actions)
    steps = int(round(seconds / period))
    rates = []
    for _ in range(repetitions):
        t0 = time.perf_counter()
        for _ in range(steps):
            vec.step(actions)
        wall = time.perf_counter() - t0
        rates.append(steps * envs / wall)
    return {
        "env_steps_per_s": float(np.median(rates)),
        "env_steps_per_s_per_repetition": rates,
        "env_count": envs,
        "env_ticks_per_step": 1,
        "env_steps_timed": steps * envs,
    }


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m stride.bench", description=__doc__.split("\n")[0])
    p.add_argument("--scenario", default="rigid_walk")
    p.add_argument("--seconds", type=float, default=5.0, help="simulated seconds per window")
    p.add_argument("--repetitions", type=int, default=3)
    p.add_argument("--envs", type=int, default=8)
    a = p.parse_args(argv)
    if a.seconds <= 0 or a.repetitions < 1 or a.envs < 1:
        p.error("--seconds > 0, --repetitions >= 1 and --envs >= 1")
    print(json.dumps(measure(a.scenario, a.seconds, a.repetitions, a.envs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
