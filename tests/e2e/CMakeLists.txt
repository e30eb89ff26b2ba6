jamflow_test(test_cli SOURCES test_cli.cpp LABELS e2e)
add_dependencies(test_cli jamflow)
