# The default humanoid (config/robots/humanoid, primitives only: runs anywhere) with every
# candidate pair.
robot:
  urdf: ../robots/humanoid/humanoid.urdf
  floating_base: true
  reference_posture:    # arms 0.1 rad out: at rest every checked pair is >= 15 mm apart
    r_shoulder_r_joint: -0.1
    l_shoulder_r_joint: 0.1
proximity:
  radii: {r: 0.005, R: 1.0}
  activation_distance: 0.01
  monitoring_distance: 0.10
  cache: ~/.cache/clearance/stpbv
  pairs:
    mode: all
    # The hip and shoulder joint clusters put three joints within a few centimetres: links two
    # joints apart inside one cluster touch by construction, at every posture (the joint limits
    # keep them apart in reality). Every other pair is checked.
    exclude:
      - [base_link, "*_hip_r_link"]
      - [base_link, "*_hip_p_link"]
      - [r_hip_y_link, r_hip_p_link]
      - [l_hip_y_link, l_hip_p_link]
      - [chest_link, "*_shoulder_r_link"]
      - [chest_link, "*_shoulder_y_link"]
      - [r_shoulder_p_link, r_shoulder_y_link]
      - [l_shoulder_p_link, l_shoulder_y_link]
  obstacles:
    - name: ball
      shape: sphere
      radius: 0.125
      frame: world
      pose: [0.45, -0.35, 0.85]
      activation_distance: 0.1
