# libs/transport over real Fast DDS (no mocks), each test on its own domain (test_domain.hpp).
clearance_add_gtest(clearance_transport_test SOURCES transport_test.cpp LIBS clearance_transport)

# The shipped QoS profile files against the topic table, as Fast DDS parses them.
clearance_add_gtest(clearance_qos_profiles_test SOURCES qos_profiles_test.cpp LIBS fastrtps)

# take() into a reserved sample allocates nothing on the calling thread.
clearance_add_gtest(clearance_transport_alloc_test SOURCES transport_alloc_test.cpp
  LIBS clearance_transport ALLOC_COUNTER)
