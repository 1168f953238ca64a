# Distance control between the head and the right gripper (eq. 19, the paper's Fig. 3-4): the
# redundant chain between them passes through face-parallel configurations; with STP-BVs the
# gradient stays continuous and the distance decays exponentially at λ/2.
name: distance_head_gripper
duration: 14.0
tasks:
  - {name: left_foot, type: frame, frame: left_foot, level: 0, gain: 20}
  - {name: right_foot, type: frame, frame: right_foot, level: 0, gain: 20}
  - {name: com, type: com, axes: [x, y], level: 0}
  - {name: collision, type: collision, level: 1}
  - {name: joint_limits, type: joint_limits, level: 3}
  - {name: posture, type: posture, level: 4, gain: 1.0}
steps:
  - name: approach
    when: {time: 0.2}
    do:
      - push: {name: head_gripper, type: distance, pair: [head, right_gripper], target: 0.01,
               level: 2, gain: 1.0}
success:
  - {error_below: {task: head_gripper, value: 0.001}}
  - no_collision
watch:
  - [head, right_gripper]
