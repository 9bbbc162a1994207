#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "evaluation/report/document.h"
#include "evaluation/report/plotter.h"
#include "evaluation/results/run_result.h"

namespace vl {

// What the report's figure and table functions draw into: the document, the
// plotter and the warnings of figures left out.
class ReportCanvas {
 public:
  // `dir` is the results' folder (run files are relative to it).
  ReportCanvas(ReportDocument* document, const GnuplotPlotter* plotter,
               std::filesystem::path dir);

  ReportDocument& document() { return document_; }
  const GnuplotPlotter& plotter() const { return plotter_; }
  // Plots `script` as assets/NAME.png and adds it to the document; a
  // warning (and false) when it cannot be drawn.
  bool AddPlot(const std::string& name, const std::string& title,
               const std::string& script);
  void Warn(const std::string& text);
  // Takes the warnings of a canvas drawn beside this one (a run's page) and
  // counts its figures in absorbed_figures().
  void Absorb(const ReportCanvas& other);

  // A run file as an absolute path (empty stays empty).
  std::filesystem::path RunFile(const std::filesystem::path& file) const;
  // A run file as the reader sees it from the results' folder.
  std::string Shown(const std::filesystem::path& file) const;

  int figures() const { return figures_; }
  int absorbed_figures() const { return absorbed_figures_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  ReportDocument& document_;
  const GnuplotPlotter& plotter_;
  std::filesystem::path dir_;
  int figures_ = 0;
  int absorbed_figures_ = 0;
  std::vector<std::string> warnings_;
};

}  // namespace vl
