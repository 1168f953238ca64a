# Where the paper's equality task gets stuck (METHOD.md §5), and an inequality does not. The
# 25 cm ball is placed just ahead of the right gripper, inside its activation distance (0.1 m).
# The reach target lies beside the ball, 3 cm from its surface: the hand has to slide around the
# ball and then come closer to it than α. The equality collision task holds the pair at α, so
# the reach stalls there; velocity dampers (control.solver: hqp) only forbid coming closer than
# their security distance, and the reach completes.
name: stuck
duration: 6.0
tasks:
  - {name: left_foot, type: frame, frame: left_foot, level: 0, gain: 20}
  - {name: right_foot, type: frame, frame: right_foot, level: 0, gain: 20}
  - {name: com, type: com, axes: [x, y], level: 0}
  - {name: collision, type: collision, pairs: self, level: 1}
  - {name: obstacle, type: collision, form: scalar, pairs: obstacles, level: 1}
  - {name: joint_limits, type: joint_limits, level: 3}
  - {name: posture, type: posture, level: 4, gain: 1.0}
steps:
  - name: place_ball
    when: {time: 0.0}
    do:
      - move_obstacle: {name: ball, frame: right_gripper, offset: [0.21, 0.0, 0.0]}
  - name: reach
    when: {time: 0.2}
    do:
      - push: {name: reach, type: position, frame: right_gripper, level: 2, gain: 1.0,
               target: {obstacle: ball, offset: [-0.02, -0.155, 0.0]}}
success:
  - {error_below: {task: reach, value: 0.02}}
  - no_collision
watch:
  - [right_gripper, ball]
