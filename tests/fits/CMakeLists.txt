# Suites of jamflow_fits are added here with jamflow_test(...).
