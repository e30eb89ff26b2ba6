# jamflow_test(NAME SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s])
# One GoogleTest executable per call, its cases registered one by one with CTest.
# Labels: the library's name, plus "stress" / "long" for the stability suite and long runs.
function(jamflow_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} jamflow_options GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    JAMFLOW_BINARY="$<TARGET_FILE:jamflow>"
    JAMFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR})
  # PROPERTIES flattens lists: escape the separators so every label reaches CTest.
  string(REPLACE ";" "\\;" labels "${T_LABELS}")
  gtest_discover_tests(${name}
    PROPERTIES LABELS "${labels}" TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(sim)
add_subdirectory(campaign)
add_subdirectory(fits)
add_subdirectory(reports)
add_subdirectory(e2e)
add_subdirectory(stress)
