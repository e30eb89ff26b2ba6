# Suites of jamflow_reports are added here with jamflow_test(...).
