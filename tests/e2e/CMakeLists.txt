jamflow_test(test_cli SOURCES test_cli.cpp LABELS e2e)
add_dependencies(test_cli jamflow)
jamflow_test(test_version_stamp SOURCES test_version_stamp.cpp LABELS e2e)
add_dependencies(test_version_stamp jamflow)
# reproduce-paper at tiny scale, end to end (issue 6): < 2 minutes on two cores.
jamflow_test(test_reproduce_tiny SOURCES test_reproduce_tiny.cpp
             LIBS jamflow_fits nlohmann_json::nlohmann_json LABELS e2e TIMEOUT 300)
add_dependencies(test_reproduce_tiny jamflow)
