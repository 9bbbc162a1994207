#include "evaluation/report/canvas.h"

#include <spdlog/spdlog.h>

namespace vl {
namespace fs = std::filesystem;

ReportCanvas::ReportCanvas(ReportDocument* document,
                           const GnuplotPlotter* plotter, fs::path dir)
    : document_(*document), plotter_(*plotter), dir_(std::move(dir)) {}

bool ReportCanvas::AddPlot(const std::string& name, const std::string& title,
                           const std::string& script) {
  std::string warning;
  const auto png = plotter_.Plot(name, title, script, &warning);
  if (!png) {
    Warn(warning);
    return false;
  }
  if (!warning.empty()) Warn(warning);
  document_.Figure(*png, title);
  ++figures_;
  return true;
}

void ReportCanvas::Warn(const std::string& text) {
  spdlog::warn("report: {}", text);
  warnings_.push_back(text);
}

void ReportCanvas::Absorb(const ReportCanvas& other) {
  warnings_.insert(warnings_.end(), other.warnings_.begin(),
                   other.warnings_.end());
  absorbed_figures_ += other.figures_ + other.absorbed_figures_;
}

fs::path ReportCanvas::RunFile(const fs::path& file) const {
  if (file.empty() || file.is_absolute()) return file;
  return dir_ / file;
}

std::string ReportCanvas::Shown(const fs::path& file) const {
  return fs::relative(RunFile(file), dir_).string();
}

}  // namespace vl
