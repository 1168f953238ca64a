# The deployment file's dds: and services: sections, and the domain overrides.
clearance_add_gtest(clearance_config_test SOURCES dds_services_test.cpp LIBS clearance_config)
