# Numerical-stability stress suite (issue 7). Black-box against sim/engine.hpp; reads the
# final state of result.h5 with the HDF5 C API. Short form: label "stress" (runs in CI);
# long form: labels "stress" and "long" (on demand: ctest -L long).
jamflow_test(test_stress_short SOURCES test_stress_short.cpp LIBS jamflow_sim jamflow_hdf5
             LABELS stress TIMEOUT 120)
jamflow_test(test_stress_long SOURCES test_stress_long.cpp LIBS jamflow_sim jamflow_hdf5
             LABELS stress long TIMEOUT 1800)

# jamflow_test's escaped list reaches the discovered-tests script as the bare words
# "LABELS stress long TIMEOUT 1800", which CTest reads as LABELS=stress plus a property named
# "long": the long form lost its "long" label. Until the helper is fixed, set both labels again
# after discovery: this include runs after gtest's (TEST_INCLUDE_FILES keep their order).
set(stress_long_tests "${CMAKE_CURRENT_BINARY_DIR}/test_stress_long[1]_tests.cmake")
set(stress_long_fix "${CMAKE_CURRENT_BINARY_DIR}/stress_long_labels.cmake")
file(WRITE "${stress_long_fix}" "
if(EXISTS \"${stress_long_tests}\")
  file(READ \"${stress_long_tests}\" content)
  string(REGEX MATCHALL \"add_test\\\\(\\\\[=\\\\[[^]]+\\\\]=\\\\]\" adds \"\${content}\")
  foreach(a IN LISTS adds)
    string(REGEX REPLACE \"^add_test\\\\(\\\\[=\\\\[(.*)\\\\]=\\\\]$\" \"\\\\1\" name \"\${a}\")
    set_tests_properties(\"\${name}\" PROPERTIES LABELS \"stress;long\" TIMEOUT 1800)
  endforeach()
endif()
")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${stress_long_fix}")
