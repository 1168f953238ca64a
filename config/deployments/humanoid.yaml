# The default humanoid (config/robots/humanoid, primitives only: runs anywhere) with every
# candidate pair.
robot:
  urdf: ../robots/humanoid/humanoid.urdf
  floating_base: true
proximity:
  radii: {r: 0.005, R: 1.0}
  activation_distance: 0.01
  monitoring_distance: 0.10
  cache: ~/.cache/clearance/stpbv
  pairs:
    mode: all
  obstacles:
    - name: ball
      shape: sphere
      radius: 0.125
      frame: world
      pose: [0.45, -0.35, 0.85]
      activation_distance: 0.1
