# Distance control between the head and the right gripper (eq. 19, the paper's Fig. 3-4): the
# redundant chain between them passes through face-parallel configurations; with STP-BVs the
# gradient stays continuous and the distance decays exponentially at λ/2. Once the gripper is
# held at α0 (|δ − α0| < 0.1 mm, where the fit of the decay ends), a lower task turns it by
# 1.1 rad about a fixed axis of the head's frame while the distance task holds it: on the
# humanoid's boxes the turn brings extended features of the two bodies parallel, where the
# polyhedra's witness points jump between them (`--volumes hull`, Fig. 4) while the STP-BVs'
# move continuously.
name: distance_head_gripper
duration: 28.0
tasks:
  - {name: left_foot, type: frame, frame: left_foot, level: 0, gain: 20}
  - {name: right_foot, type: frame, frame: right_foot, level: 0, gain: 20}
  - {name: com, type: com, axes: [x, y], level: 0}
  - {name: collision, type: collision, level: 1}
  - {name: joint_limits, type: joint_limits, level: 4}
  - {name: posture, type: posture, level: 5, gain: 1.0}
steps:
  - name: approach
    when: {time: 0.2}
    do:
      - push: {name: head_gripper, type: distance, pair: [head, right_gripper], target: 0.01,
               level: 2, gain: 1.0}
  - name: turn
    when: {error_below: {task: head_gripper, value: 0.0001}}
    do:
      - push: {name: turn, type: orientation, frame: right_gripper, reference_frame: head,
               level: 3, gain: 0.2, target: {turn: [0.55, 0.9, 0.3]}}
success:
  - {error_below: {task: head_gripper, value: 0.001}}
  - no_collision
watch:
  - [head, right_gripper]
