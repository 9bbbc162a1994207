# The vl-bench report: a document writer (HTML, Markdown, tables as CSV), a
# gnuplot plotter, and one function per figure and table over typed results;
# the static site of published reports.
vl_library(vl_report
  SOURCES document.cc plotter.cc canvas.cc baseline.cc tables.cc figures.cc
    feasibility.cc report.cc site.cc
  PUBLIC_LIBS vl_results
  PRIVATE_LIBS vl_metrics vl_base spdlog::spdlog)
