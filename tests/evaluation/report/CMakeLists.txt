vl_test(report_test
  SOURCES feasibility_test.cc figures_test.cc report_test.cc site_test.cc
  LIBS vl_report vl_bench vl_results)
# Renders report.html in headless Chromium (a few seconds per page).
vl_test(report_browser_test
  SOURCES report_browser_test.cc
  LIBS vl_report vl_bench vl_results
  LABELS slow)
