vl_test(report_test
  SOURCES report_test.cc
  LIBS vl_report vl_bench)
# Renders report.html in headless Chromium (a few seconds per page).
vl_test(report_browser_test
  SOURCES report_browser_test.cc
  LIBS vl_report vl_bench
  LABELS slow)
