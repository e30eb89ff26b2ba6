# Suites of jamflow_fits. Synthetic data come from gsl_rng with fixed seeds (synthetic.hpp),
# so every run sees the same numbers; tolerances are statistical (3σ, binomial, χ² quantiles).
set(FITS_TEST_LIBS jamflow_fits GSL::gsl fmt::fmt)
jamflow_test(test_fits_theory SOURCES test_theory.cpp LIBS ${FITS_TEST_LIBS} LABELS fits TIMEOUT 60)
jamflow_test(test_fits_models SOURCES test_models.cpp LIBS ${FITS_TEST_LIBS} LABELS fits TIMEOUT 60)
jamflow_test(test_fits_coverage SOURCES test_coverage.cpp LIBS ${FITS_TEST_LIBS} LABELS fits TIMEOUT 120)
jamflow_test(test_fits_window SOURCES test_window.cpp LIBS ${FITS_TEST_LIBS} LABELS fits TIMEOUT 60)
jamflow_test(test_fits_collapse SOURCES test_collapse.cpp LIBS ${FITS_TEST_LIBS} LABELS fits TIMEOUT 60)
jamflow_test(test_fits_crossover SOURCES test_crossover.cpp LIBS ${FITS_TEST_LIBS} LABELS fits TIMEOUT 120)
jamflow_test(test_fits_failures SOURCES test_failures.cpp LIBS ${FITS_TEST_LIBS} LABELS fits TIMEOUT 60)
jamflow_test(test_fits_table SOURCES test_table.cpp LIBS ${FITS_TEST_LIBS} LABELS fits TIMEOUT 60)
# Whole-command test of `jamflow fit`: needs the executable.
jamflow_test(test_fits_cmd SOURCES test_cmd_fit.cpp LIBS ${FITS_TEST_LIBS} nlohmann_json::nlohmann_json LABELS fits TIMEOUT 60)
add_dependencies(test_fits_cmd jamflow)
# About a minute: 40 crossover fits with 200 bootstrap replicas each. CI skips "long".
# Only the one label: jamflow_test passes LABELS to gtest_discover_tests PROPERTIES, where a
# second label would be read as a property name and dropped.
jamflow_test(test_fits_crossover_coverage_long SOURCES test_crossover_coverage_long.cpp LIBS ${FITS_TEST_LIBS} LABELS long TIMEOUT 600)
