# Suites of jamflow_campaign are added here with jamflow_test(...).
