# JVRC-1 (an HRP-class humanoid, ../shared/models/jvrc1) with a pair set in the spirit of the
# paper's 116 HRP-2 self-collision pairs (METHOD.md §4): each arm and hand against the torso, the
# head, the other arm and hand and the leg on its side, and the legs against each other. Bodies
# linked by a joint are left out (joint limits cover them). Plus the paper's 25 cm ball.
robot:
  urdf: ${CLEARANCE_SHARED}/models/jvrc1/urdf/jvrc1.urdf
  package_paths:
    jvrc_description: ${CLEARANCE_SHARED}/models/jvrc1
  floating_base: true
proximity:
  radii: {r: 0.005, R: 1.0}      # STP-BV small and big radii (m), as the reference files
  activation_distance: 0.01       # alpha of eq. 14 (m), the paper's value
  monitoring_distance: 0.10       # pairs farther than this (broad phase) are culled (m)
  cache: ~/.cache/clearance/stpbv
  pairs:
    mode: explicit
    groups:
      right_arm: [R_SHOULDER_Y_S, R_ELBOW_P_S, R_ELBOW_Y_S, R_WRIST_Y_S]
      left_arm: [L_SHOULDER_Y_S, L_ELBOW_P_S, L_ELBOW_Y_S, L_WRIST_Y_S]
      right_hand: [R_UTHUMB_S, R_UINDEX_S, R_ULITTLE_S]
      left_hand: [L_UTHUMB_S, L_UINDEX_S, L_ULITTLE_S]
      right_leg: [R_HIP_Y_S, R_KNEE_S, R_ANKLE_P_S]
      left_leg: [L_HIP_Y_S, L_KNEE_S, L_ANKLE_P_S]
      torso: [PELVIS_S, WAIST_R_S]
      head: [NECK_P_S]
    include:
      - [right_arm, left_arm]
      - [right_arm, left_hand]
      - [left_arm, right_hand]
      - [right_arm, torso]
      - [left_arm, torso]
      - [right_hand, torso]
      - [left_hand, torso]
      - [right_arm, head]
      - [left_arm, head]
      - [right_hand, head]
      - [left_hand, head]
      - [right_arm, right_leg]
      - [left_arm, left_leg]
      - [right_leg, left_leg]
  obstacles:
    - name: ball                  # the paper's known obstacle: a 25 cm ball
      shape: sphere
      radius: 0.125
      frame: world
      pose: [0.45, -0.35, 0.85]
      activation_distance: 0.1
