# Suites of jamflow_reports: the pieces, then whole reports of a workspace written by hand.
jamflow_test(test_report_parts SOURCES test_report_parts.cpp
             LIBS jamflow_reports jamflow_fits fmt::fmt LABELS reports TIMEOUT 60)
jamflow_test(test_report_tables SOURCES test_report_tables.cpp
             LIBS jamflow_reports jamflow_campaign jamflow_fits jamflow_sim jamflow_hdf5 fmt::fmt
                  nlohmann_json::nlohmann_json
             LABELS reports TIMEOUT 120)
