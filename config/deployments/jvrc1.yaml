# JVRC-1 (an HRP-class humanoid, ../shared/models/jvrc1) with a pair set in the spirit of the
# paper's 116 HRP-2 self-collision pairs (METHOD.md §4): each arm and hand against the torso, the
# head, the other arm and hand and the leg on its side, and the legs against each other. Bodies
# linked by a joint are left out (joint limits cover them). Plus the paper's 25 cm ball.
robot:
  urdf: ${CLEARANCE_SHARED}/models/jvrc1/urdf/jvrc1.urdf
  package_paths:
    jvrc_description: ${CLEARANCE_SHARED}/models/jvrc1
  floating_base: true
  reference_posture:    # HRP's half-sitting, shallower: knees and elbows off their limits (at 0
    R_HIP_P: -0.2       # they sit exactly on them, where the simulated robot clamps every
    R_KNEE: 0.4         # command that would straighten them further)
    R_ANKLE_P: -0.2
    L_HIP_P: -0.2
    L_KNEE: 0.4
    L_ANKLE_P: -0.2
    R_ELBOW_P: -0.3
    L_ELBOW_P: -0.3
  frames:               # roles -> links: scenarios name roles, so they run on every robot
    head: NECK_P_S
    right_gripper: R_WRIST_Y_S
    left_gripper: L_WRIST_Y_S
    right_wrist: R_WRIST_Y_S
    left_wrist: L_WRIST_Y_S
    right_foot: R_ANKLE_P_S
    left_foot: L_ANKLE_P_S
    chest: WAIST_R_S
    pelvis: PELVIS_S
    left_knee: L_KNEE_S
    right_elbow: R_ELBOW_P_S
    left_thigh: L_HIP_Y_S
    right_elbow_neighbour: PELVIS_S     # two_contacts: the bodies next to the right elbow and wrist
    right_wrist_neighbour: R_HIP_Y_S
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
    activation:           # distance_head_gripper drives this pair to 1 cm (eq. 19): its own
      - {pair: [NECK_P_S, R_WRIST_Y_S], distance: 0.005}   # collision activation sits below that
      - {pair: [NECK_P_S, R_UINDEX_S], distance: 0.005}    # and so do the fingers beside the wrist,
      - {pair: [NECK_P_S, R_UTHUMB_S], distance: 0.005}    # which otherwise hold the hand 1 cm off
      - {pair: [NECK_P_S, R_ULITTLE_S], distance: 0.005}   # the neck and block the distance task
  obstacles:
    - name: ball                  # the paper's known obstacle: a 25 cm ball
      shape: sphere
      radius: 0.125
      frame: world
      pose: [0.45, -0.35, 0.85]
      activation_distance: 0.1
control:
  rate_hz: 200                # the one source of dt
  lambda: 2.0                 # default task gain (1/s)
  mu: 5.0                     # transition decay of eq. 7 (1/s), >= 2 lambda; slower where mu x the plain jump > 0.8 q-ddot max
  collision_gain: 10.0        # lambda of the self-collision task (1/s)
  collision_rows: 5           # N_c of eq. 18
  max_acceleration: 20.0      # q-ddot max (rad/s^2): the stop ramp's slope
  staleness_states: 3
  stop_ramp: 0.1              # s
  velocity_limit_scale: 0.15    # of the URDF limits: the fastest joint can stop within the ramp
scenario: ../scenarios/distance_head_gripper.yaml
dds:
  domain: 0                       # CLEARANCE_DOMAIN_ID or --domain override it
  qos_profiles: ../qos/clearance.xml
services:                         # loop threads (and their DDS threads): SCHED_FIFO priority, CPU
  robot_state: {priority: 80}     # a refused priority or pin is a warning, not a failure
  controller: {priority: 70}      # no cpu: with SCHED_FIFO, a service pinned to one core can
  proximity: {priority: 60}       # livelock Fast DDS 2.9's asynchronous writer thread (README)
  sequencer: {priority: 0}
