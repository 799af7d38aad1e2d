# rigid_walk with stride's extension: a once-per-step integral of the boom speed's error added
# to the H-LIP's desired speed (controller.velocity_integrator, docs/controller.md). Not the
# paper's controller: it feeds back the very signal velocity_error_mps grades, so that error
# is small here by construction and says nothing about the H-LIP's model.
include: rigid_walk.yaml
scenario:
  name: rigid_walk_integrator
  description: rigid_walk plus integral feedback of the boom speed (an extension, not the paper's)
controller:
  velocity_integrator:
    enabled: true
