# Two simultaneous contacts (a constructed case of the paper's Fig. 2). First, two distance
# tasks (eq. 19) bring the right elbow and the right wrist to the bodies beside them (roles
# right_elbow_neighbour, right_wrist_neighbour) inside their activation distance, the elbow 6 mm
# and the wrist 1 mm below α = 1 cm, with no avoidance in the stack (5 s: the normalised distance
# rows converge as exp(-λt/2)). Then the collision task is pushed (here the scalar form, eq.
# 14-16; two_contacts uses the multi-dimensional eq. 18) and a lower task pulls the shallow pair,
# the wrist, into its neighbour. The scalar task's single row weights each pair by δ − α, so it
# hardly sees the shallow pair: the pull drives the wrist in while the elbow leaves, until the
# sum of squares is back where it was. With one row per pair both pairs hold.
name: two_contacts_scalar
duration: 9.0
tasks:
  - {name: left_foot, type: frame, frame: left_foot, level: 0, gain: 20}
  - {name: right_foot, type: frame, frame: right_foot, level: 0, gain: 20}
  - {name: com, type: com, axes: [x, y], level: 0}
  - {name: posture, type: posture, level: 4, gain: 1.0}
steps:
  - name: approach
    when: {time: 0.1}
    do:
      - push: {name: elbow_chest, type: distance, pair: [right_elbow, right_elbow_neighbour], target: 0.004,
               level: 2, gain: 2.0}
      - push: {name: wrist_pelvis, type: distance, pair: [right_wrist, right_wrist_neighbour], target: 0.009,
               level: 2, gain: 2.0}
  - name: in_contact
    when: {time: 5.0}
    do:
      - remove: elbow_chest
      - remove: wrist_pelvis
      - push: {name: collision, type: collision, form: scalar, level: 1}
      - push: {name: pull, type: distance, pair: [right_wrist, right_wrist_neighbour], target: -0.01, level: 3,
               gain: 8.0}
success:
  - {reached: in_contact}
  - no_collision
watch:
  - [right_elbow, right_elbow_neighbour]
  - [right_wrist, right_wrist_neighbour]
