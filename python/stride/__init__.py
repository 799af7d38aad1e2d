"""stride: STRIDE's scenarios, simulation, controllers, run folders and logs from Python.

The compiled part (``stride._stride``) is the same C++ the ``stride`` command runs, so a scenario
run here with a seed gives the run ``stride sim`` gives with that seed. docs/python.md is the
guide; the learning environments are in :mod:`stride.envs`.

    import stride
    sc = stride.load_scenario("rigid_walk", {"scenario.duration_s": 5})
    summary = stride.run(sc, out="runs/py_walk")      # what `stride sim` writes
    sim, ctrl = stride.Simulation(sc), stride.Controller(sc)
    obs = sim.read(); ctrl.reset(obs)
    for _ in range(1000):
        sim.write(ctrl.update(obs)); obs = sim.read()
"""

import json as _json

from ._stride import (  # noqa: F401  (the module's public names)
    JOINT_NAMES,
    ConfigError,
    Controller,
    ControllerState,
    JointCommand,
    JointMode,
    Observation,
    Scenario,
    Side,
    Simulation,
    WalkState,
    controller_types,
)
from . import _stride
from .runs import Run, read_log, read_run  # noqa: F401

__all__ = [
    "JOINT_NAMES", "ConfigError", "Controller", "ControllerState", "Side", "WalkState",
    "scenario_from_yaml", "JointCommand", "JointMode", "Observation",
    "Scenario", "Simulation", "controller_types", "load_scenario", "run", "Run", "read_run",
    "read_log",
]


def _yaml_value(value):
    """An override's value as the YAML text `--set` takes (JSON is YAML)."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    return _json.dumps(value)


def load_scenario(scenario, overrides=None):
    """A scenario by name (config/scenarios/) or path, with overrides applied in order.

    ``overrides``: a dict ``{"controller.hlip.velocity_desired_mps": 0.1, ...}`` or a list of
    ``"key=value"`` strings, exactly what ``stride sim --set`` takes. A bad key or value raises
    :class:`stride.ConfigError` naming it.
    """
    pairs = []
    if overrides is None:
        pass
    elif isinstance(overrides, dict):
        pairs = [(str(k), _yaml_value(v)) for k, v in overrides.items()]
    else:
        for item in overrides:
            if not isinstance(item, str) or "=" not in item:
                raise ValueError(f"stride.load_scenario: override {item!r}: expected 'key=value'")
            k, v = item.split("=", 1)
            pairs.append((k, v))
    return _stride._load_scenario(str(scenario), pairs)


def scenario_from_yaml(text, source="<yaml>"):
    """A scenario from a resolved tree, e.g. a run folder's config.yaml."""
    return _stride._scenario_from_yaml(text, source)


def run(scenario, out=None):
    """Runs ``scenario`` (a Scenario, or a name/path) as ``stride sim`` does and returns its
    summary (summary.json as a dict). ``out``: the run folder to write (None: none)."""
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    return _json.loads(_stride._run(scenario, "" if out is None else str(out)))
