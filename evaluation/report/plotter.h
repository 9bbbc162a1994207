#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace vl {

// `text` as a gnuplot string literal (single quotes; a quote is doubled).
std::string GnuplotQuote(const std::string& text);

// Draws figures with gnuplot into a report's assets folder.
class GnuplotPlotter {
 public:
  // `program`: a path, or a name looked up on PATH. When it is not found,
  // every Plot is a warning instead of a figure.
  GnuplotPlotter(const std::string& program, std::filesystem::path assets);

  // Writes a figure's numbers to assets/FILE; returns its path.
  std::filesystem::path WriteData(const std::string& file,
                                  const std::string& data) const;
  // Runs `script` through gnuplot with the output set to assets/NAME.png
  // (900x540 PNG): the PNG, or nullopt with *warning saying why it was left
  // out; a PNG with *warning set when gnuplot warned while drawing it.
  std::optional<std::filesystem::path> Plot(const std::string& name,
                                            const std::string& title,
                                            const std::string& script,
                                            std::string* warning) const;

 private:
  std::filesystem::path program_;  // Empty when not found.
  std::filesystem::path assets_;
};

}  // namespace vl
