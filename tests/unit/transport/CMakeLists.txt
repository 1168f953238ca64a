# The shipped QoS profile files against the topic table, as Fast DDS parses them.
clearance_add_gtest(clearance_qos_profiles_test SOURCES qos_profiles_test.cpp LIBS fastrtps)
