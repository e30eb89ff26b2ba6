# jamflow_test(NAME SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s])
# One GoogleTest executable per call, its cases registered one by one with CTest.
# Labels: the library's name, plus "stress" / "long" for the stability suite and long runs.
function(jamflow_test name)
  cmake_parse_arguments(T "" "TIMEOUT;ENVIRONMENT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} jamflow_options GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    JAMFLOW_BINARY="$<TARGET_FILE:jamflow>"
    JAMFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name}
    PROPERTIES TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
  # Labels are set after discovery: gtest_discover_tests writes its PROPERTIES into the
  # generated script as bare words, so a list ("stress;long") kept only its first label.
  # The generated script defines ${name}_TESTS; this include runs after it.
  set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  set(environment "")
  if(T_ENVIRONMENT)  # (one variable; set here for the same reason as the labels)
    set(environment " ENVIRONMENT \"${T_ENVIRONMENT}\"")
  endif()
  file(WRITE "${labels_file}"
    "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${T_LABELS}\"${environment})\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
endfunction()

add_subdirectory(sim)
add_subdirectory(campaign)
add_subdirectory(fits)
add_subdirectory(reports)
add_subdirectory(e2e)
add_subdirectory(stress)
if(JAMFLOW_BUILD_BENCH)  # the study driver is a bench/ program
  add_subdirectory(study)
endif()
