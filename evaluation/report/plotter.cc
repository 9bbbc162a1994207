#include "evaluation/report/plotter.h"

#include "localizer/base/file_util.h"
#include "localizer/base/process.h"

namespace vl {
namespace fs = std::filesystem;

std::string GnuplotQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

GnuplotPlotter::GnuplotPlotter(const std::string& program, fs::path assets)
    : program_(program.find('/') != std::string::npos ? fs::path(program)
                                                      : FindTool(program, "")),
      assets_(std::move(assets)) {
  if (!program_.empty() && !fs::exists(program_)) program_.clear();
}

fs::path GnuplotPlotter::WriteData(const std::string& file,
                                   const std::string& data) const {
  const fs::path path = assets_ / file;
  WriteFileAtomic(path, data);
  return path;
}

std::optional<fs::path> GnuplotPlotter::Plot(const std::string& name,
                                             const std::string& title,
                                             const std::string& script,
                                             std::string* warning) const {
  if (program_.empty()) {
    *warning = "gnuplot not found; figure '" + title + "' left out";
    return std::nullopt;
  }
  const fs::path script_file = assets_ / (name + ".gp");
  const fs::path png = assets_ / (name + ".png");
  WriteFileAtomic(script_file,
                  "set terminal pngcairo size 900,540 font 'Sans,10'\n"
                  "set output " +
                      GnuplotQuote(png.string()) + "\n" + script);
  fs::remove(png);
  ProcessOptions po;
  po.argv = {program_.string(), script_file.string()};
  po.log_file = assets_ / (name + ".log");
  const ProcessResult r = RunProcess(po);
  if (!r.ok() || !fs::exists(png) || fs::file_size(png) == 0) {
    *warning = "gnuplot failed on " + script_file.string() + " (" +
               r.Describe() + "); figure '" + title + "' left out";
    return std::nullopt;
  }
  // A drawn figure whose script gnuplot warned about (a column it could not
  // read, a range it could not plot) is kept, its log with it.
  const std::string log = ReadFile(po.log_file);
  if (log.find("warning") != std::string::npos ||
      log.find("Warning") != std::string::npos) {
    *warning = "gnuplot warned on " + script_file.string() + ": " +
               log.substr(0, log.find('\n'));
    return png;
  }
  fs::remove(po.log_file);
  return png;
}

}  // namespace vl
