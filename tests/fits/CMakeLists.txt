# Suites of jamflow_fits. Synthetic data come from gsl_rng with fixed seeds (synthetic.hpp).
jamflow_test(test_fits_theory SOURCES test_theory.cpp LIBS jamflow_fits LABELS fits TIMEOUT 60)
