# Numerical-stability stress suite (issue 7). Black-box against sim/engine.hpp; reads the
# final state of result.h5 with the HDF5 C API. Short form: label "stress" (runs in CI);
# long form: labels "stress" and "long" (on demand: ctest -L long).
jamflow_test(test_stress_short SOURCES test_stress_short.cpp LIBS jamflow_sim jamflow_hdf5
             LABELS stress TIMEOUT 120)
jamflow_test(test_stress_long SOURCES test_stress_long.cpp LIBS jamflow_sim jamflow_hdf5
             LABELS stress long TIMEOUT 1800)
