# The default humanoid (config/robots/humanoid, primitives only: runs anywhere) with every
# candidate pair.
robot:
  urdf: ../robots/humanoid/humanoid.urdf
  floating_base: true
  reference_posture:    # arms 0.1 rad out: at rest every checked pair is >= 15 mm apart
    r_shoulder_r_joint: -0.1
    l_shoulder_r_joint: 0.1
  frames:               # roles -> links: scenarios name roles, so they run on every robot
    head: head_link
    right_gripper: r_gripper_link
    left_gripper: l_gripper_link
    right_wrist: r_wrist_link
    left_wrist: l_wrist_link
    right_foot: r_ankle_r_link
    left_foot: l_ankle_r_link
    chest: chest_link
    pelvis: base_link
    left_knee: l_knee_link
    right_elbow: r_elbow_link
    left_thigh: l_hip_p_link
    right_elbow_neighbour: chest_link   # two_contacts: the bodies next to the right elbow and wrist
    right_wrist_neighbour: r_hip_p_link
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
    activation:           # distance_head_gripper drives this pair to 1 cm (eq. 19): its own
      - {pair: [head_link, r_gripper_link], distance: 0.005}   # collision activation sits below that
  obstacles:
    - name: ball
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
  velocity_limit_scale: 0.33    # of the URDF limits: the fastest joint can stop within the ramp
scenario: ../scenarios/distance_head_gripper.yaml
dds:
  domain: 0                       # CLEARANCE_DOMAIN_ID or --domain override it
  qos_profiles: ../qos/clearance.xml
services:                         # loop threads (and their DDS threads): SCHED_FIFO priority, CPU
  robot_state: {priority: 80}     # a refused priority or pin is a warning, not a failure
  controller: {priority: 70}      # no cpu: with SCHED_FIFO, a service pinned to one core can
  proximity: {priority: 60}       # livelock Fast DDS 2.9's asynchronous writer thread (README)
  sequencer: {priority: 0}
