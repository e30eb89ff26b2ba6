# Suites of jamflow_sim are added here with jamflow_test(...).
