# Grasp while walking (the paper's Fig. 7). A scripted kinematic walk (4 steps of 0.15 m, 0.8 s
# each: feet and CoM first, with feed-forward references), collision avoidance second, then gaze,
# gripper orientation and grasp of a ball ahead (a target, not an obstacle). After the grasp the
# orientation and grasp tasks are removed and a right-arm extension task is pushed.
name: grasp_walk
duration: 8.0
tasks:
  - {name: left_foot, type: frame, frame: left_foot, level: 0}
  - {name: right_foot, type: frame, frame: right_foot, level: 0}
  # The CoM first lowers 6 cm (bent knees: a straight leg is singular for the stride).
  - {name: com, type: com, level: 1, gain: 1.5, target: {offset: [0.0, 0.0, -0.06]}}
  - {name: collision, type: collision, level: 2}
  - {name: joint_limits, type: joint_limits, level: 5}
  - {name: posture, type: posture, level: 6, gain: 1.0}
steps:
  - name: walk
    when: {time: 1.5}
    do:
      - walk: {steps: 4, length: 0.175, duration: 0.8}
  - name: look
    when: {time: 1.7}
    do:
      - push: {name: gaze, type: gaze, frame: head, axis: [1, 0, 0], level: 3, gain: 1.0,
               target: {frame: pelvis, offset: [1.0, -0.2, 0.1]}}
  - name: reach
    when: {time: 3.0}
    do:
      - push: {name: gripper_orientation, type: orientation, frame: right_gripper, level: 4,
               gain: 1.0, axes: [rx, ry]}
      - push: {name: grasp, type: position, frame: right_gripper, level: 4, gain: 1.0,
               target: {frame: pelvis, offset: [1.0, -0.2, 0.1]}}
  - name: grasped
    when: {error_below: {task: grasp, value: 0.02}}
    do:
      - remove: gripper_orientation
      - remove: grasp
      - push: {name: extend, type: position, frame: right_gripper, level: 4, gain: 1.0,
               target: {offset: [0.1, -0.1, -0.25]}}
success:
  - {reached: grasped}
  - {error_below: {task: extend, value: 0.01}}
  - no_collision
