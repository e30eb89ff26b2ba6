# Numerical-stability stress suite (issue 7). Black-box against sim/engine.hpp; reads the
# final state of result.h5 with the HDF5 C API (hand-built starts are written with sim/hdf5_file.hpp;
# the dilute case takes its Enskog value from fits/theory.hpp). Short form: label "stress" (runs in CI);
# long form: labels "stress" and "long" (on demand: ctest -L long).
jamflow_test(test_stress_short SOURCES test_stress_short.cpp LIBS jamflow_sim jamflow_hdf5 jamflow_fits
             LABELS stress TIMEOUT 120)
jamflow_test(test_stress_long SOURCES test_stress_long.cpp LIBS jamflow_sim jamflow_hdf5
             LABELS stress long TIMEOUT 1800)
