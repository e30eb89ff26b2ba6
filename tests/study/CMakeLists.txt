# The run-time-against-error study driver (bench/study, issue 7) at its small scale: every group
# of the plan run through the engine in seconds, then its tables checked (label "study").
# The study runs once, as CTest fixture setups (the directory emptied, then the 112 runs), and
# every case reads its output: each case is a process of its own, and would otherwise run it again.
set(study_small_dir "${CMAKE_CURRENT_BINARY_DIR}/small")
add_test(NAME study_small_clean COMMAND ${CMAKE_COMMAND} -E rm -rf "${study_small_dir}")
add_test(NAME study_small_run COMMAND $<TARGET_FILE:study> --scale small --jobs 2 --out "${study_small_dir}")
set_tests_properties(study_small_clean PROPERTIES FIXTURES_SETUP study_small_clean LABELS study)
set_tests_properties(study_small_run PROPERTIES FIXTURES_REQUIRED study_small_clean FIXTURES_SETUP study_small
                     LABELS study TIMEOUT 300)
jamflow_test(test_study_small SOURCES test_study_small.cpp LABELS study TIMEOUT 300)
target_compile_definitions(test_study_small PRIVATE JAMFLOW_STUDY_BINARY="$<TARGET_FILE:study>"
                           JAMFLOW_STUDY_DIR="${study_small_dir}")
add_dependencies(test_study_small study)
# The cases need the fixture (set after gtest discovery, as jamflow_test sets its labels).
set(fixture_file "${CMAKE_CURRENT_BINARY_DIR}/test_study_small_fixture.cmake")
file(WRITE "${fixture_file}"
  "if(test_study_small_TESTS)\n  set_tests_properties(\${test_study_small_TESTS} PROPERTIES FIXTURES_REQUIRED study_small)\nendif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${fixture_file}")
