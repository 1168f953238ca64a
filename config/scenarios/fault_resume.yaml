# Safety: faults injected mid-motion. A stale proximity frame, then a NaN in the robot state:
# each time the command ramps to zero within the stop ramp, holds, and resumes from rest through
# the transition law when the inputs are good again.
name: fault_resume
duration: 5.0
tasks:
  - {name: left_foot, type: frame, frame: left_foot, level: 0, gain: 20}
  - {name: right_foot, type: frame, frame: right_foot, level: 0, gain: 20}
  - {name: com, type: com, axes: [x, y], level: 0}
  - {name: collision, type: collision, level: 1}
  - {name: reach, type: position, frame: right_gripper, level: 2, gain: 0.8,
     target: {offset: [0.15, 0.0, 0.15]}}
  - {name: joint_limits, type: joint_limits, level: 3}
  - {name: posture, type: posture, level: 4, gain: 1.0}
steps:
  - name: stale_proximity
    when: {time: 0.5}
    do:
      - fault: {input: proximity, kind: stale, for: 0.3}
  - name: nan_state
    when: {time: 1.5}
    do:
      - fault: {input: state, kind: nan, for: 0.2}
success:
  - {error_below: {task: reach, value: 0.03}}
  - no_collision
