"""A controller written in Python, run inside stride's 1 kHz loop (`controller.type: python`,
docs/python.md): the C++ H-LIP, through the `stride` module, with a residual on its step.

This is the shape a learned residual policy takes before it is deployed in C++: Python sees every
observation and returns every command. With zero residuals it is the paper's controller, so
config/scenarios/python_walk.yaml walks exactly as rigid_walk does (tests/python check it).

Keys of its `controller` section (besides type, rate_hz, module, python_path):
  hlip_controller: the H-LIP's own controller section (config/controller/hlip_walk.yaml)
  step_length_residual_m, step_time_residual_s: constant residuals (default 0)
"""

import yaml

import stride

_KEYS = {"type", "rate_hz", "module", "python_path", "damping_kd_Nms_per_rad", "hlip_controller",
         "step_length_residual_m", "step_time_residual_s"}


class HlipResidual:
    def __init__(self, context):
        config = context["config"]
        unknown = sorted(set(config) - _KEYS)
        if unknown:
            raise ValueError(f"controller.{unknown[0]}: unknown key (known: {sorted(_KEYS)})")
        if "hlip_controller" not in config:
            raise ValueError("controller.hlip_controller: missing (the H-LIP's section)")
        tree = yaml.safe_load(context["scenario_yaml"])
        tree["controller"] = config["hlip_controller"]
        scenario = stride.scenario_from_yaml(yaml.safe_dump(tree), "controller.hlip_controller")
        self.hlip = stride.Controller(scenario)
        self.residual = (float(config.get("step_length_residual_m", 0.0)),
                         float(config.get("step_time_residual_s", 0.0)))

    def reset(self, obs):
        self.hlip.reset(obs)
        self.hlip.set_step_residual(*self.residual)

    def update(self, obs):
        return self.hlip.update(obs)

    def state(self):
        return self.hlip.state()

    def request_stop(self):
        self.hlip.request_stop()

    def set_velocity_desired(self, v_mps):
        self.hlip.velocity_desired_mps = v_mps
