# rigid_walk with a trained residual policy deployed in C++ (controller.type hlip_policy): the
# plain H-LIP plus the step residual of examples/policies/residual_push.json, trained by
# examples/learning/train_residual.py under held pushes (docs/tutorials/train-a-policy.md).
# No Python runs: the policy file's MLP is evaluated every 50 ticks in the loop.
include: rigid_walk.yaml
scenario:
  name: policy_walk
  description: rigid ground, H-LIP P1 + a learned step residual (examples/policies/residual_push.json)
controller:
  type: hlip_policy
  policy_file: ../../examples/policies/residual_push.json
