# The paper's known obstacle: the 25 cm ball (the deployment's `ball`, activation 0.1 m) placed in
# the right hand's path. The hand reaches straight through where the ball is and is held back at
# the activation distance; on the return swing it comes back to where it started. With
# --no-avoidance the hand goes into the ball.
name: ball_obstacle
duration: 8.0
tasks:
  - {name: left_foot, type: frame, frame: left_foot, level: 0, gain: 20}
  - {name: right_foot, type: frame, frame: right_foot, level: 0, gain: 20}
  - {name: com, type: com, axes: [x, y], level: 0}
  - {name: collision, type: collision, pairs: self, level: 1}
  - {name: obstacle, type: collision, form: scalar, pairs: obstacles, level: 1}  # the paper's scalar form: the ball pairs of one arm have near-parallel gradients
  - {name: joint_limits, type: joint_limits, level: 3}
  - {name: posture, type: posture, level: 4, gain: 1.0}
steps:
  - name: place_ball
    when: {time: 0.0}
    do:
      - move_obstacle: {name: ball, frame: right_gripper, offset: [0.25, 0.0, 0.10]}
  - name: reach
    when: {time: 0.2}
    do:
      - push: {name: reach, type: position, frame: right_gripper, level: 2, gain: 1.0,
               target: {offset: [0.35, 0.0, 0.10]}}
  - name: return
    when: {time: 3.0}
    do:
      - move_target: {name: reach, target: {offset: [-0.35, 0.0, -0.10]}}
success:
  - {error_below: {task: reach, value: 0.01}}
  - no_collision
watch:
  - [right_gripper, ball]
