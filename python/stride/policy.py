"""Policies exported for the C++ loop: a small MLP in stride's policy file format.

``export_mlp(path, layers, obs_mean, obs_std, ...)`` writes what ``controller.type: hlip_policy``
runs at 1 kHz with no Python (src/policy/mlp.hpp holds the format); ``MlpPolicy`` evaluates the
same file in numpy. The observation is the environment's step-residual observation
(``stride.envs.StrideWalk(action="step_residual").observation_names``).

    layers = [(W1, b1, "tanh"), (W2, b2, "tanh")]      # numpy arrays, W of shape (out, in)
    stride.policy.export_mlp("policy.json", layers, mean, std, ticks_per_step=10)
"""

import json
import os

import numpy as np

from . import _stride

FORMAT = "stride-mlp-1"
_ACTIVATIONS = {"tanh": np.tanh, "relu": lambda x: np.maximum(x, 0.0), "linear": lambda x: x}


def observation_names():
    """The step-residual observation's names, the inputs every exported policy takes."""
    return list(_stride.POLICY_OBSERVATION_NAMES)


def export_mlp(path, layers, obs_mean, obs_std, ticks_per_step=1, step_length_scale_m=0.05,
               step_time_scale_s=0.05, metadata=None):
    """Writes a policy file. ``layers``: [(weight (out, in), bias (out,), activation)], the last
    with 2 outputs (step length, step time, each in [-1, 1] after clipping)."""
    names = observation_names()
    mean = np.asarray(obs_mean, dtype=np.float64).reshape(-1)
    std = np.asarray(obs_std, dtype=np.float64).reshape(-1)
    if mean.shape != (len(names),) or std.shape != (len(names),):
        raise ValueError(f"export_mlp: obs_mean and obs_std need {len(names)} values")
    out_layers = []
    width = len(names)
    for i, (w, b, act) in enumerate(layers):
        w = np.asarray(w, dtype=np.float64)
        b = np.asarray(b, dtype=np.float64).reshape(-1)
        if w.ndim != 2 or w.shape[1] != width or b.shape != (w.shape[0],):
            raise ValueError(f"export_mlp: layer {i}: weight {w.shape}, bias {b.shape}, "
                             f"input {width}")
        if act not in _ACTIVATIONS:
            raise ValueError(f"export_mlp: layer {i}: activation {act!r} ({sorted(_ACTIVATIONS)})")
        # repr of a float64 round-trips exactly through JSON.
        out_layers.append({"weight": w.tolist(), "bias": b.tolist(), "activation": act})
        width = w.shape[0]
    if width != 2:
        raise ValueError(f"export_mlp: the last layer has {width} outputs, a step residual 2")
    doc = {"format": FORMAT, "observation": names, "obs_mean": mean.tolist(),
           "obs_std": std.tolist(), "layers": out_layers, "action": "step_residual",
           "ticks_per_step": int(ticks_per_step),
           "step_length_scale_m": float(step_length_scale_m),
           "step_time_scale_s": float(step_time_scale_s), "metadata": metadata or {}}
    tmp = os.fspath(path) + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(doc, f)
    os.replace(tmp, path)


class MlpPolicy:
    """A policy file evaluated in numpy (the C++ one: ``stride._stride.MlpPolicy``)."""

    def __init__(self, path):
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
        if doc.get("format") != FORMAT:
            raise ValueError(f"{path}: format: expected {FORMAT!r}")
        self.info = {k: doc[k] for k in ("action", "ticks_per_step", "step_length_scale_m",
                                          "step_time_scale_s")}
        self.mean = np.array(doc["obs_mean"])
        self.std = np.array(doc["obs_std"])
        self.layers = [(np.array(l["weight"]), np.array(l["bias"]), l["activation"])
                       for l in doc["layers"]]

    def act(self, obs):
        x = (np.asarray(obs, dtype=np.float64) - self.mean) / self.std
        for w, b, act in self.layers:
            x = _ACTIVATIONS[act](x @ w.T + b)
        return np.clip(np.nan_to_num(x, nan=0.0, posinf=0.0, neginf=0.0), -1.0, 1.0)
