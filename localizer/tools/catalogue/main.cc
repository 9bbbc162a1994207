// vl-catalogue: a folder of localization models found by name or by place
// (localizer/model/catalogue.h; usage in README.md beside this file).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "localizer/base/command_line.h"
#include "localizer/base/error.h"
#include "localizer/base/tool_main.h"
#include "localizer/geo/geodesy.h"
#include "localizer/geo/lat_lon_argument.h"
#include "localizer/model/catalogue.h"

namespace {

std::string Fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

// One line per entry: name, where it is, how big, which file.
void PrintEntry(const vl::CatalogueEntry& e) {
  std::string where = "no coverage area";
  if (e.coverage) {
    where = Fixed(e.coverage->centre.lat, 6) + "," +
            Fixed(e.coverage->centre.lon, 6) + " radius " +
            Fixed(e.coverage->radius_m, 1) + " m";
  }
  char crc[9];
  std::snprintf(crc, sizeof(crc), "%08x", e.crc32);
  std::cout << e.name << "\t" << where << "\t" << e.frames << " frames\t"
            << e.points << " points\t" << e.bytes << " bytes\tcrc32 " << crc
            << "\t" << e.file.string() << "\n";
}

int Add(const std::string& dir, const std::vector<std::string>& models,
        const std::string& name) {
  if (!name.empty() && models.size() != 1)
    throw vl::UsageError("add: --name names one model; give one MODEL");
  std::vector<vl::ModelCatalogue::FileToAdd> files;
  for (const std::string& model : models) {
    files.push_back({model, name.empty()
                                ? std::filesystem::path(model).stem().string()
                                : name});
  }
  vl::ModelCatalogue catalogue(dir);
  for (const vl::CatalogueEntry& e : catalogue.AddFiles(files)) PrintEntry(e);
  return 0;
}

// Reading a catalogue that does not exist is a mistake (a typo), not an
// empty catalogue; only `add` creates one.
const std::string& Existing(const std::string& dir) {
  if (!std::filesystem::is_directory(dir))
    throw vl::FileError(dir, "no such catalogue folder");
  return dir;
}

int List(const std::string& dir) {
  const vl::ModelCatalogue catalogue(Existing(dir));
  for (const vl::CatalogueEntry& e : catalogue.entries()) PrintEntry(e);
  return 0;
}

int FindNear(const vl::ModelCatalogue& catalogue, const std::string& near) {
  const vl::LatLonArgument at = vl::ParseLatLon(near, "--near", true);
  const double radius_m =
      at.third.value_or(vl::ModelChoiceOptions{}.max_distance_m);
  if (!(radius_m >= 0.0)) throw vl::UsageError("--near: RADIUS_M must be >= 0");
  const auto matches = catalogue.FindNear(at.point, radius_m);
  if (matches.empty()) {
    // The same message as vl-localize's choice, naming the nearest model.
    vl::ModelChoiceOptions options;
    options.max_distance_m = radius_m;
    vl::ChooseModel(catalogue, at.point, options);
  }
  for (const vl::CatalogueMatch& m : matches) {
    std::cout << Fixed(m.distance_m, 1) << " m\t";
    PrintEntry(m.entry);
  }
  return 0;
}

int Find(const std::string& dir, const std::string& near,
         const std::string& name) {
  if (near.empty() == name.empty())
    throw vl::UsageError(
        "find: give one of --near LAT,LON[,RADIUS_M] or --name N");
  const vl::ModelCatalogue catalogue(Existing(dir));
  if (!near.empty()) return FindNear(catalogue, near);
  const auto entry = catalogue.FindByName(name);
  if (!entry) {
    throw vl::Error("catalogue " + catalogue.dir().string() +
                    " has no model named '" + name + "'");
  }
  PrintEntry(*entry);
  return 0;
}

int Remove(const std::string& dir, const std::string& name) {
  vl::ModelCatalogue catalogue(Existing(dir));
  if (!catalogue.Remove(name)) {
    throw vl::Error("catalogue " + catalogue.dir().string() +
                    " has no model named '" + name + "'");
  }
  std::cout << "vl-catalogue: removed " << name << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vl::RunTool("vl-catalogue", [&]() -> int {
    CLI::App app{
        "A folder of localization models (.vlm) with an index, found by name "
        "or by place."};
    app.require_subcommand(1);
    std::string dir, name, near;
    std::vector<std::string> models;
    CLI::App* add = app.add_subcommand(
        "add",
        "Copy models into the catalogue and index them (coverage "
        "area, geo origin, size and checksum)");
    add->add_option("DIR", dir, "Catalogue folder (created if missing)")
        ->required();
    add->add_option("MODEL", models, "Model files (.vlm)")->required();
    add->add_option("--name", name,
                    "Name in the catalogue of the one MODEL "
                    "(default: its file name without .vlm)");
    CLI::App* list = app.add_subcommand("list", "One line per model");
    list->add_option("DIR", dir, "Catalogue folder")->required();
    CLI::App* find = app.add_subcommand(
        "find", "Models near a position, nearest first, or one by name");
    find->add_option("DIR", dir, "Catalogue folder")->required();
    find->add_option("--near", near,
                     "LAT,LON[,RADIUS_M]: models whose coverage area is "
                     "within RADIUS_M (default " +
                         Fixed(vl::ModelChoiceOptions{}.max_distance_m, 0) +
                         ") of the position");
    find->add_option("--name", name, "The model of this name");
    CLI::App* remove =
        app.add_subcommand("remove", "Drop a model and its file");
    remove->add_option("DIR", dir, "Catalogue folder")->required();
    remove->add_option("NAME", name, "Model name")->required();
    if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
      return *exit_code;
    }
    if (add->parsed()) return Add(dir, models, name);
    if (list->parsed()) return List(dir);
    if (find->parsed()) return Find(dir, near, name);
    return Remove(dir, name);
  });
}
