# The scripted kinematic walk of grasp_walk on its own: the CoM lowers 6 cm (a straight leg is
# singular for the stride), then 4 steps of 0.175 m, 0.8 s each. The feet and the CoM track
# references with feed-forward velocities; the support foot must stay within 1 mm.
name: walk
duration: 5.5
tasks:
  - {name: left_foot, type: frame, frame: left_foot, level: 0, gain: 20}
  - {name: right_foot, type: frame, frame: right_foot, level: 0, gain: 20}
  - {name: com, type: com, level: 1, gain: 1.5, target: {offset: [0.0, 0.0, -0.06]}}
  - {name: collision, type: collision, level: 2}
  - {name: joint_limits, type: joint_limits, level: 5}
  - {name: posture, type: posture, level: 6, gain: 1.0}
steps:
  - name: walk
    when: {time: 1.5}
    do:
      - walk: {steps: 4, length: 0.175, duration: 0.8}
success:
  - {reached: walk}
  - {error_below: {task: com, value: 0.005}}
  - no_collision
