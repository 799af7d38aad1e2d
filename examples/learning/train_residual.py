#!/usr/bin/python3
"""Train a residual policy over the H-LIP under held propeller pushes, with a compact PPO on
Debian's python3-torch, and export it for the C++ loop (controller.type: hlip_policy).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/learning/train_residual.py \\
        --minutes 30 --out runs/train_residual     # or --iterations 662 to repeat it exactly
    ./build/release/stride evaluate config/benchmarks/policy.yaml       # scored beside the H-LIP

The task (docs/tutorials/train-a-policy.md): walk at 0.2 m/s on rigid ground (rigid_walk, the
plain H-LIP underneath), and from a time drawn in [3.0, 3.6] s a held push fore of a force drawn
in [6, 9] N (--force; a quarter of the episodes have none, so the policy learns not to spoil a
plain walk). The policy acts every 100 control periods (10 Hz, --ticks) with the environment's
step residual:
a correction of the H-LIP's step length (x 0.05 m) and of its next step's duration (x 0.05 s).
Reward: the environment's speed tracking, plus 1 per second upright, minus 5 for a fall.

PPO (Schulman et al. 2017, "Proximal Policy Optimization Algorithms"): clipped surrogate,
generalised advantage estimation (Schulman et al. 2016), a Gaussian policy whose mean is a
tanh MLP (the exported one) and a separate value MLP. Everything is seeded; torch runs one
thread, the environments another process's worth of work in C++.

Writes to --out: policy.json (the deterministic policy, stride's policy file), progress.csv
(one row per iteration), and a checkpoint of the best policy by evaluation return.
"""

import argparse
import csv
import json
import os
import sys
import time

import numpy as np
import torch
import torch.nn as nn

import stride
import stride.envs
import stride.policy

EPISODE_S = 9.0
# Surviving the push is the point: 1 per second upright next to the speed tracking (at most 1
# per second), and a fall costs 5. The policy this trained learned to survive partly by walking
# fast (0.45 m/s off over 30 s); 0.2 per second upright gave no better speed (0.36 m/s off) and
# fewer surviving pushes (docs/tutorials/train-a-policy.md, both measured).
REWARD = {"alive_reward_per_s": 1.0, "fall_penalty": 5.0}


def push_overrides(no_push_share, force_range):
    def draw(rng):
        if rng.uniform() < no_push_share:
            return {"sim.disturbances": "[]"}
        start = rng.uniform(3.0, 3.6)
        force = rng.uniform(*force_range)
        return {"sim.disturbances": f"[{{propeller: horizontal, type: step, "
                                    f"start_s: {start:.4f}, magnitude_N: {force:.3f}}}]"}
    return draw


def mlp(n_in, hidden, n_out):
    return nn.Sequential(nn.Linear(n_in, hidden), nn.Tanh(), nn.Linear(hidden, hidden), nn.Tanh(),
                         nn.Linear(hidden, n_out))


class ActorCritic(nn.Module):
    def __init__(self, n_obs, n_act, hidden, init_std):
        super().__init__()
        self.pi = mlp(n_obs, hidden, n_act)
        self.v = mlp(n_obs, hidden, 1)
        self.log_std = nn.Parameter(torch.full((n_act,), float(np.log(init_std))))
        with torch.no_grad():  # start at the plain H-LIP: a near-zero mean residual
            self.pi[-1].weight.mul_(0.01)
            self.pi[-1].bias.zero_()

    def mean(self, x):
        return torch.tanh(self.pi(x))

    def dist(self, x):
        return torch.distributions.Normal(self.mean(x), self.log_std.exp())


class Normalizer:
    """Running mean and variance of the observations (frozen into the exported file)."""

    def __init__(self, n):
        self.n, self.mean, self.m2 = 0, np.zeros(n), np.zeros(n)

    def update(self, x):
        for row in x:
            self.n += 1
            d = row - self.mean
            self.mean += d / self.n
            self.m2 += d * (row - self.mean)

    @property
    def std(self):
        return np.maximum(np.sqrt(self.m2 / max(self.n - 1, 1)), 1e-2)

    def __call__(self, x):
        return (x - self.mean) / self.std


def export(path, model, norm, meta, ticks):
    layers = []
    linears = [m for m in model.pi if isinstance(m, nn.Linear)]
    for i, lin in enumerate(linears):
        layers.append((lin.weight.detach().double().numpy(), lin.bias.detach().double().numpy(),
                       "tanh"))
    stride.policy.export_mlp(path, layers, norm.mean, norm.std, ticks_per_step=ticks,
                             metadata=meta)


def evaluate(model, norm, seeds, ticks, force_range):
    """Mean return and falls of the deterministic policy on fixed episodes (held-out seeds)."""
    env = stride.envs.StrideWalk(ticks_per_step=ticks, episode_s=EPISODE_S,
                                 episode_overrides=push_overrides(0.0, force_range), **REWARD)
    returns, falls = [], 0
    for s in seeds:
        obs, _ = env.reset(seed=int(s))
        total = 0.0
        while True:
            with torch.no_grad():
                a = model.mean(torch.as_tensor(norm(obs), dtype=torch.float32)).double().numpy()
            obs, r, term, trunc, _ = env.step(a)
            total += r
            if term or trunc:
                falls += int(term)
                break
        returns.append(total)
    return float(np.mean(returns)), falls


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--out", default="runs/train_residual")
    p.add_argument("--minutes", type=float, default=30.0, help="wall-clock training budget")
    p.add_argument("--iterations", type=int, default=0, help="stop after this many (0: no cap)")
    p.add_argument("--envs", type=int, default=8)
    p.add_argument("--steps", type=int, default=128, help="environment steps per env and iteration")
    p.add_argument("--hidden", type=int, default=64)
    p.add_argument("--seed", type=int, default=3)
    p.add_argument("--eval-every", type=int, default=10)
    p.add_argument("--eval-episodes", type=int, default=16)
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--init-std", type=float, default=0.3, help="exploration noise at the start")
    p.add_argument("--ticks", type=int, default=100, help="control periods per decision")
    p.add_argument("--force", type=float, nargs=2, default=[6.0, 9.0], metavar=("MIN", "MAX"),
                   help="held push force range, N")
    a = p.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    torch.set_num_threads(1)
    torch.manual_seed(a.seed)
    np.random.seed(a.seed)

    vec = stride.envs.VecStrideWalk(num_envs=a.envs, ticks_per_step=a.ticks,
                                    episode_s=EPISODE_S,
                                    episode_overrides=push_overrides(0.25, a.force),
                                    **REWARD)
    n_obs, n_act = vec.single_observation_space.shape[0], vec.single_action_space.shape[0]
    model = ActorCritic(n_obs, n_act, a.hidden, a.init_std)
    opt = torch.optim.Adam(model.parameters(), lr=a.lr)
    norm = Normalizer(n_obs)
    gamma, lam, clip, epochs, minibatch = 0.99, 0.95, 0.2, 5, 256
    # Evaluation episodes: the top seeds, which training (drawing from 0 .. 2^31 - 2) all but never uses.
    eval_seeds = np.arange(a.eval_episodes) + 2**31 - 1 - a.eval_episodes

    obs, _ = vec.reset(seed=a.seed * 1000)
    norm.update(obs)
    ep_ret = np.zeros(a.envs)
    t0 = time.time()
    best = -np.inf
    progress = open(os.path.join(a.out, "progress.csv"), "w", newline="")
    log = csv.writer(progress)
    log.writerow(["iteration", "env_steps", "wall_s", "episodes", "train_return_mean",
                  "train_falls", "eval_return_mean", "eval_falls", "policy_std"])
    base_eval = evaluate(model, norm, eval_seeds, a.ticks, a.force)
    log.writerow([0, 0, 0.0, 0, "", "", base_eval[0], base_eval[1],
                  float(model.log_std.exp().mean())])
    print(f"iteration 0: eval return {base_eval[0]:.3f}, falls {base_eval[1]}/{len(eval_seeds)}",
          flush=True)
    it = 0
    env_steps = 0
    while True:
        it += 1
        O = np.zeros((a.steps, a.envs, n_obs))
        A = np.zeros((a.steps, a.envs, n_act))
        LP = np.zeros((a.steps, a.envs))
        R = np.zeros((a.steps, a.envs))
        V = np.zeros((a.steps + 1, a.envs))
        DONE = np.zeros((a.steps, a.envs))
        finished, falls = [], 0
        for t in range(a.steps):
            x = torch.as_tensor(norm(obs), dtype=torch.float32)
            with torch.no_grad():
                d = model.dist(x)
                act = d.sample()
                LP[t] = d.log_prob(act).sum(-1).numpy()
                V[t] = model.v(x).squeeze(-1).numpy()
            O[t], A[t] = norm(obs), act.numpy()
            obs, rew, term, trunc, infos = vec.step(act.double().numpy())
            R[t] = rew
            ep_ret += rew
            for i in np.flatnonzero(term | trunc):
                if trunc[i] and not term[i]:
                    # A time limit is not an end of the task: bootstrap from the last state.
                    final = infos["final_observation"][i]
                    with torch.no_grad():
                        R[t, i] += gamma * float(model.v(torch.as_tensor(
                            norm(final), dtype=torch.float32)))
                finished.append(ep_ret[i])
                falls += int(term[i])
                ep_ret[i] = 0.0
            DONE[t] = term | trunc
            norm.update(obs)
        env_steps += a.steps * a.envs
        with torch.no_grad():
            V[a.steps] = model.v(torch.as_tensor(norm(obs), dtype=torch.float32)).squeeze(-1)
        adv = np.zeros_like(R)
        last = np.zeros(a.envs)
        for t in reversed(range(a.steps)):
            nonterminal = 1.0 - DONE[t]
            delta = R[t] + gamma * V[t + 1] * nonterminal - V[t]
            last = delta + gamma * lam * nonterminal * last
            adv[t] = last
        ret = adv + V[:-1]
        flat = lambda z: torch.as_tensor(z.reshape(a.steps * a.envs, *z.shape[2:]),
                                         dtype=torch.float32)
        bo, ba, blp, badv, bret = flat(O), flat(A), flat(LP), flat(adv), flat(ret)
        badv = (badv - badv.mean()) / (badv.std() + 1e-8)
        n = bo.shape[0]
        gen = torch.Generator().manual_seed(a.seed * 100003 + it)
        for _ in range(epochs):
            perm = torch.randperm(n, generator=gen)
            for k in range(0, n, minibatch):
                idx = perm[k:k + minibatch]
                d = model.dist(bo[idx])
                ratio = (d.log_prob(ba[idx]).sum(-1) - blp[idx]).exp()
                pg = -torch.min(ratio * badv[idx],
                                ratio.clamp(1 - clip, 1 + clip) * badv[idx]).mean()
                vf = ((model.v(bo[idx]).squeeze(-1) - bret[idx]) ** 2).mean()
                loss = pg + 0.5 * vf
                opt.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(model.parameters(), 0.5)
                opt.step()
        wall = time.time() - t0
        done = (a.iterations and it >= a.iterations) or wall > 60.0 * a.minutes
        ev = ("", "")
        if it % a.eval_every == 0 or done:
            ev = evaluate(model, norm, eval_seeds, a.ticks, a.force)
            meta = {"iteration": it, "env_steps": env_steps, "eval_return_mean": ev[0],
                    "eval_falls": ev[1], "seed": a.seed, "trainer": "examples/learning/"
                    "train_residual.py"}
            export(os.path.join(a.out, "policy_last.json"), model, norm, meta, a.ticks)
            if ev[0] > best:
                best = ev[0]
                export(os.path.join(a.out, "policy.json"), model, norm, meta, a.ticks)
        log.writerow([it, env_steps, round(wall, 1), len(finished),
                      float(np.mean(finished)) if finished else "", falls, ev[0], ev[1],
                      float(model.log_std.exp().mean())])
        progress.flush()
        print(f"iteration {it}: {env_steps} steps, {wall:.0f} s, train return "
              f"{np.mean(finished) if finished else float('nan'):.3f} ({len(finished)} episodes, "
              f"{falls} falls)" + (f", eval {ev[0]:.3f} falls {ev[1]}" if ev[0] != "" else ""),
              flush=True)
        if done:
            break
    progress.close()
    with open(os.path.join(a.out, "result.json"), "w") as f:
        json.dump({"baseline_eval_return": base_eval[0], "baseline_eval_falls": base_eval[1],
                   "best_eval_return": best, "iterations": it, "env_steps": env_steps,
                   "wall_s": time.time() - t0}, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
