# Arm against leg (the paper's Fig. 6, α = 1 cm): the left hand, hanging beside the left thigh,
# is driven to a point in front of the thigh; the straight way goes through the leg, so the
# left arm / left leg pairs engage and the hand goes around. With --no-avoidance it goes through.
# The reach's gain is 0.45: at 1.0 JVRC-1's first pair crossed α at 0.15 m/s, faster than its
# row could brake within q̈_max·dt a cycle (0.12 rad/s steps); at 0.7 the humanoid's gripper
# still crossed at 0.15 m/s (0.24 rad/s steps), at 0.45 it crosses at 0.11 m/s (0.081 rad/s).
name: arm_leg
duration: 10.0
tasks:
  - {name: left_foot, type: frame, frame: left_foot, level: 0, gain: 20}
  - {name: right_foot, type: frame, frame: right_foot, level: 0, gain: 20}
  - {name: com, type: com, axes: [x, y], level: 0}
  - {name: collision, type: collision, level: 1}
  - {name: joint_limits, type: joint_limits, level: 3}
  - {name: posture, type: posture, level: 4, gain: 1.0}
steps:
  - name: reach
    when: {time: 0.2}
    do:
      - push: {name: hand_to_leg, type: position, frame: left_gripper, level: 2, gain: 0.45,
               target: {frame: left_thigh, offset: [0.10, -0.08, -0.2]}}
success:
  - {error_below: {task: hand_to_leg, value: 0.01}}
  - no_collision
watch:
  - [left_gripper, left_thigh]
