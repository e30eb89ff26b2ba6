# The run-time-against-error study driver (bench/study, issue 7) at its small scale: every group
# of the plan run through the engine in seconds, then its tables checked (label "study").
jamflow_test(test_study_small SOURCES test_study_small.cpp LABELS study TIMEOUT 300)
target_compile_definitions(test_study_small PRIVATE JAMFLOW_STUDY_BINARY="$<TARGET_FILE:study>")
add_dependencies(test_study_small study)
