# JVRC-1 with every candidate pair: all pairs of its 35 bodies minus pairs on one rigid body and
# adjacent pairs (one joint between them, counting through links without geometry, as MoveIt).
robot:
  urdf: ${CLEARANCE_SHARED}/models/jvrc1/urdf/jvrc1.urdf
  package_paths:
    jvrc_description: ${CLEARANCE_SHARED}/models/jvrc1
  floating_base: true
proximity:
  radii: {r: 0.005, R: 1.0}
  activation_distance: 0.01
  monitoring_distance: 0.10
  cache: ~/.cache/clearance/stpbv
  pairs:
    mode: all
