# Grasp while walking (the paper's Fig. 7). A scripted kinematic walk (5 steps of 0.175 m, 0.8 s
# each: feet and CoM first, with feed-forward references), collision avoidance second, then gaze,
# gripper orientation and grasp of a ball ahead (a target, not an obstacle). After the grasp the
# orientation and grasp tasks are removed and a right-arm extension task is pushed.
# The ball is placed 0.9 m ahead of the pelvis, 0.25 m to the right and 0.2 m up when the reach
# starts (3 s, mid-walk): the robot walks on toward it, and the default humanoid's 0.61 m arm
# reaches it from the last stance (1 m ahead, 0.1 m up was out of its reach). Five steps, not
# four: the reach draws the base back by 4-9 cm, and four left it short of +0.5 m.
name: grasp_walk
duration: 12.0
tasks:
  - {name: left_foot, type: frame, frame: left_foot, level: 0, gain: 20}
  - {name: right_foot, type: frame, frame: right_foot, level: 0, gain: 20}
  # The CoM first lowers 6 cm (bent knees: a straight leg is singular for the stride).
  - {name: com, type: com, level: 1, gain: 1.5, target: {offset: [0.0, 0.0, -0.06]}}
  - {name: collision, type: collision, level: 2}
  - {name: joint_limits, type: joint_limits, level: 5}
  - {name: posture, type: posture, level: 6, gain: 1.0}
steps:
  - name: walk
    when: {time: 1.5}
    do:
      - walk: {steps: 5, length: 0.175, duration: 0.8}
  - name: look
    when: {time: 1.7}
    do:
      - push: {name: gaze, type: gaze, frame: head, axis: [1, 0, 0], level: 3, gain: 1.0,
               target: {frame: pelvis, offset: [0.9, -0.25, 0.2]}}
  - name: reach
    when: {time: 3.0}
    do:
      - push: {name: gripper_orientation, type: orientation, frame: right_gripper, level: 4,
               gain: 1.0, axes: [rx, ry]}
      - push: {name: grasp, type: position, frame: right_gripper, level: 4, gain: 1.0,
               target: {frame: pelvis, offset: [0.9, -0.25, 0.2]}}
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
