# The stack of tasks: the projection solver against a dense-SVD reference, the controller's
# transitions and safety, and the control cycle's allocations.
clearance_add_gtest(clearance_control_priority_test SOURCES priority_test.cpp
  LIBS clearance_control)

clearance_add_gtest(clearance_controller_test SOURCES controller_test.cpp LIBS clearance_control)

clearance_add_gtest(clearance_control_alloc_test SOURCES control_alloc_test.cpp
  LIBS clearance_control ALLOC_COUNTER)

clearance_add_gtest(clearance_task_jacobian_test SOURCES task_jacobian_test.cpp
  LIBS clearance_control)

clearance_add_gtest(clearance_hqp_test SOURCES hqp_test.cpp LIBS clearance_control)
