# The report library (decimation, timings.txt, the written file's data).
pgdvio_add_test(test_report SOURCES test_report.cpp
  LIBS pgdvio::report pgdvio::eval pgdvio::io nlohmann_json::nlohmann_json fmt::fmt)
# Reports opened in Debian's headless Chromium (skips without /usr/bin/chromium).
pgdvio_add_test(test_report_browser SOURCES test_report_browser.cpp
  LIBS pgdvio::report pgdvio::io opencv_core opencv_imgcodecs fmt::fmt)
# The built `pgdvio report` and `pgdvio run --report`.
pgdvio_add_test(test_report_cli SOURCES test_report_cli.cpp
  LIBS pgdvio::report pgdvio::io nlohmann_json::nlohmann_json fmt::fmt)
add_dependencies(test_report_cli pgdvio)
