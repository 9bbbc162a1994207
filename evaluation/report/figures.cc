#include "evaluation/report/figures.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "evaluation/metrics/metrics.h"
#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/stats.h"

namespace vl {
namespace fs = std::filesystem;

namespace {

const std::string kNextPlot = ", \\\n     ";

// The CSV, or nullopt (a warning when it exists but cannot be read).
std::optional<CsvTable> TryCsv(ReportCanvas* canvas, const fs::path& path) {
  if (path.empty() || !fs::exists(path)) return std::nullopt;
  try {
    return ReadCsv(path, {.allow_short_rows = true});
  } catch (const Error& e) {
    canvas->Warn(e.what());
    return std::nullopt;
  }
}

// One line of an error CDF and its row in the figure's table.
struct CdfSeries {
  std::string setting;  // The run's setting; empty for the peer and methods.
  std::string kind;     // "filtered", "raw", the peer's or method's name.
  fs::path errors_csv;  // Per-frame errors (absolute).
  const ErrorSummary* errors = nullptr;
  const ErrorSummary* baseline = nullptr;  // The baseline's, if any.
  std::string colour;                      // A gnuplot colour spec.
  int dash = 1;
};

// The series of a group: filtered and raw per run, the peer's once (the
// group's runs share it; drawn in black) and the other methods' once (in
// greys).
std::vector<CdfSeries> CdfSeriesOf(ReportCanvas* canvas,
                                   const std::vector<const RunResult*>& runs,
                                   const Baseline& baseline) {
  std::vector<CdfSeries> series;
  int colour = 0;
  bool peer_drawn = false, methods_drawn = false;
  for (const RunResult* run : runs) {
    const RunResult* base = baseline.Find(run->id);
    const std::string setting = SettingLabel(run->settings);
    const std::string lc = std::to_string(++colour);
    const auto summary = [](const std::optional<ErrorSummary>& e) {
      return e ? &*e : nullptr;
    };
    series.push_back(
        {setting, "filtered", canvas->RunFile(run->files.errors_csv),
         summary(run->errors), base ? summary(base->errors) : nullptr, lc, 1});
    series.push_back(
        {setting, "raw", canvas->RunFile(run->files.raw_errors_csv),
         summary(run->raw), base ? summary(base->raw) : nullptr, lc, 2});
    if (!peer_drawn && run->peer) {
      const PeerResult& peer = *run->peer;
      series.push_back(
          {"", peer.peer, canvas->RunFile(peer.files.errors_csv),
           summary(peer.errors),
           base && base->peer ? summary(base->peer->errors) : nullptr,
           "rgb 'black'", 1});
      peer_drawn = !peer.files.errors_csv.empty();
    }
    if (!methods_drawn && !run->methods.empty()) {
      // Greys, dashed.
      const char* greys[] = {"#404040", "#707070", "#a0a0a0"};
      int i = 0;
      for (const MethodResult& m : run->methods) {
        series.push_back(
            {"", m.name, canvas->RunFile(m.files.errors_csv), summary(m.errors),
             nullptr, std::string("rgb '") + greys[i % 3] + "'", 3 + i % 3});
        ++i;
      }
      methods_drawn = true;
    }
  }
  return series;
}

// The baseline's median, p90 and p95 as points at their fractions.
std::string BaselinePoints(const ErrorSummary& base) {
  std::ostringstream out;
  out << "# baseline median, p90, p95\n";
  for (const auto& [q, v] : {std::pair{0.5, base.position_m.median},
                             {0.9, base.position_m.p90},
                             {0.95, base.position_m.p95}}) {
    out << v << ' ' << q * base.coverage << '\n';
  }
  return out.str();
}

// One method's estimate on the trajectory figure: vl's filtered trajectory
// or the peer's, its per-frame errors and the p95 above which a frame is a
// tail frame.
struct TrajectorySeries {
  std::string method;  // "vl" or the peer's name.
  fs::path errors_csv;
  CsvTable table;
  double p95_m = 0.0;
};

// vl's series and, when the run has a peer with per-frame errors, the
// peer's.
std::vector<TrajectorySeries> TrajectorySeriesOf(ReportCanvas* canvas,
                                                 const RunResult& run,
                                                 const fs::path& errors,
                                                 const CsvTable& table) {
  std::vector<TrajectorySeries> series;
  const auto p95 = [](const std::optional<ErrorSummary>& e) {
    return e ? e->position_m.p95 : INFINITY;
  };
  series.push_back({"vl", errors, table, p95(run.errors)});
  if (run.peer && run.peer->errors) {
    const fs::path peer = canvas->RunFile(run.peer->files.errors_csv);
    if (auto t = TryCsv(canvas, peer)) {
      series.push_back({run.peer->peer, peer, *t, p95(run.peer->errors)});
    }
  }
  return series;
}

// The smallest and largest finite values of `column`; nullopt if none.
std::optional<std::pair<double, double>> Extent(const CsvTable& table,
                                                const std::string& column) {
  double low = INFINITY, high = -INFINITY;
  for (double v : table.Values(column)) {
    if (!std::isfinite(v)) continue;
    low = std::min(low, v);
    high = std::max(high, v);
  }
  if (high < low) return std::nullopt;
  return std::make_pair(low, high);
}

// The ground plane's two axes (0 x, 1 y, 2 z), in order. An ENU world has z
// up: x-y, unless the route spans z widely (at least a tenth of its
// largest span) and x or y hardly (under a quarter of z's), as in a camera
// frame with y down (KITTI), whose ground is x-z. A walk's bobbing spans z
// more than a straight route's width spans y, so the least-spanned axis is
// not the up one.
std::pair<int, int> PlaneAxes(const CsvTable& errors) {
  double span[3] = {0, 0, 0};
  const char* columns[3] = {"gt_x", "gt_y", "gt_z"};
  for (int i = 0; i < 3; ++i) {
    if (const auto e = Extent(errors, columns[i])) {
      span[i] = e->second - e->first;
    }
  }
  const double largest = std::max({span[0], span[1], span[2]});
  if (span[2] > 0.0 && span[2] >= 0.1 * largest) {
    const int narrow = span[1] <= span[0] ? 1 : 0;
    if (span[narrow] < 0.25 * span[2]) {
      return narrow == 1 ? std::make_pair(0, 2) : std::make_pair(1, 2);
    }
  }
  return {0, 1};
}

// Ranges for the plane (a, b) drawn at equal scale: a straight route's
// narrow axis is widened to a quarter of the long one (centred on the ground
// truth), else gnuplot draws a sliver and warns of an extreme aspect ratio.
// Empty when there is nothing to widen.
std::string PlaneRanges(const CsvTable& errors, int a, int b) {
  const auto ea = Extent(errors, std::string("gt_") + "xyz"[a]);
  const auto eb = Extent(errors, std::string("gt_") + "xyz"[b]);
  if (!ea || !eb) return "";
  const double span_a = ea->second - ea->first;
  const double span_b = eb->second - eb->first;
  const double least = 0.25 * std::max(span_a, span_b);
  const auto range = [&](const std::string& axis, std::pair<double, double> e) {
    const double centre = 0.5 * (e.first + e.second);
    return "set " + axis + "range [" + FormatNumber(centre - 0.5 * least, 6) +
           ":" + FormatNumber(centre + 0.5 * least, 6) + "]\n";
  };
  if (least <= 0.0) return "";
  if (span_b < least) return range("y", *eb);
  if (span_a < least) return range("x", *ea);
  return "";
}

// "I:J", gnuplot's 1-based columns of PREFIX + the axes' letters.
std::string GnuplotColumns(const CsvTable& table, const std::string& prefix,
                           int a, int b) {
  const auto column = [&](int axis) {
    return std::to_string(table.Column(prefix + "xyz"[axis]) + 1);
  };
  return column(a) + ":" + column(b);
}

// An axis of the plane (a, b): east and north when it is an ENU world's
// ground (x, y), else the axis' letter.
std::string AxisLabel(int axis, int a, int b) {
  if (a == 0 && b == 1) return axis == 0 ? "x east (m)" : "y north (m)";
  return std::string(1, "xyz"[axis]) + " (m)";
}

// The rows of a series' table whose position error is above its p95.
std::vector<const CsvRow*> TailRows(const TrajectorySeries& s) {
  std::vector<const CsvRow*> rows;
  const std::vector<double>& errors = s.table.Values("position_m");
  for (std::size_t i = 0; i < errors.size(); ++i) {
    if (errors[i] > s.p95_m) rows.push_back(&s.table.rows()[i]);
  }
  return rows;
}

// The series' plot commands (after the ground truth's): vl's estimate
// coloured by its error, a peer's in grey, and its tail frames circled
// (vl) or boxed (the peer), from NAME_<method>_tails.dat.
std::string TrajectoryPlots(ReportCanvas* canvas, const std::string& name,
                            const TrajectorySeries& s, int a, int b) {
  const bool vl = s.method == "vl";
  std::string plot = ", " + GnuplotQuote(s.errors_csv.string()) + " using " +
                     GnuplotColumns(s.table, "est_", a, b);
  plot += vl ? ":" + std::to_string(s.table.Column("position_m") + 1) +
                   " with points pt 7 ps 0.5 lc palette title "
                   "'vl estimate (colour: position error)'"
             : " with points pt 1 ps 0.6 lc rgb '#808080' title " +
                   GnuplotQuote(s.method + " estimate");
  std::ostringstream data;
  // Comma-separated, as the figure reads its CSVs.
  data << "# est_"
       << "xyz"[a] << ",est_"
       << "xyz"[b] << " (tail frames)\n";
  const int ea = s.table.Column(std::string("est_") + "xyz"[a]);
  const int eb = s.table.Column(std::string("est_") + "xyz"[b]);
  const std::vector<const CsvRow*> tails = TailRows(s);
  for (const CsvRow* row : tails) {
    data << s.table.Text(*row, ea) << ',' << s.table.Text(*row, eb) << '\n';
  }
  if (tails.empty()) return plot;
  const fs::path file = canvas->plotter().WriteData(
      name + "_" + s.method + "_tails.dat", data.str());
  return plot + kNextPlot + GnuplotQuote(file.string()) +
         " using 1:2 with points pt " +
         (vl ? "6 ps 2 lc rgb 'red'" : "4 ps 2 lc rgb 'black'") + " title " +
         GnuplotQuote(s.method + " tail frames (error > p95 " +
                      FormatNumber(s.p95_m) + " m)");
}

// The series' tail frames as rows of the figure's table.
void AppendTailRows(const TrajectorySeries& s, ReportTable* table) {
  for (const CsvRow* row : TailRows(s)) {
    std::vector<std::string> cells = {s.method};
    for (const char* c : {"t", "position_m"}) {
      cells.push_back(s.table.Text(*row, s.table.Column(c)));
    }
    cells.push_back(FormatNumber(s.p95_m));
    for (const char* c : {"gt_x", "gt_y", "gt_z", "est_x", "est_y", "est_z"}) {
      cells.push_back(s.table.Text(*row, s.table.Column(c)));
    }
    table->rows.push_back(std::move(cells));
  }
}
}  // namespace

void ErrorCdfFigure(ReportCanvas* canvas, const std::string& name,
                    const std::string& group,
                    const std::vector<const RunResult*>& runs,
                    const Baseline& baseline) {
  std::ostringstream plots;
  ReportTable t;
  t.header = {"setting",           "kind",      "frames",
              "median m",          "p90 m",     "p95 m",
              "baseline median m", "Δ median m"};
  int line = 0;
  double smallest = 0.01;  // Metres: the x axis starts at 1 cm or below.
  for (const CdfSeries& s : CdfSeriesOf(canvas, runs, baseline)) {
    const auto table = TryCsv(canvas, s.errors_csv);
    if (!table || !s.errors) continue;
    const std::vector<double>& errors = table->Values("position_m");
    const int total = std::max<int>(s.errors->gt_frames, table->size());
    std::ostringstream data;
    data << "# position_m fraction_of_gt_frames\n0 0\n";
    for (const auto& [e, f] : ErrorCdf(errors, total)) {
      data << e << ' ' << f << '\n';
      if (e > 0) smallest = std::min(smallest, e);
    }
    const std::string id = name + "_" + std::to_string(line);
    const std::string label =
        s.setting.empty() ? s.kind : s.setting + " " + s.kind;
    plots << (line ? kNextPlot : "plot ")
          << GnuplotQuote(canvas->plotter().WriteData(id + ".dat", data.str()))
          << " using 1:2 with steps lw 2 dt " << s.dash << " lc " << s.colour
          << " title " << GnuplotQuote(label);
    std::optional<double> base_median;
    if (s.baseline) {
      base_median = s.baseline->position_m.median;
      plots << kNextPlot
            << GnuplotQuote(canvas->plotter().WriteData(
                   id + "_baseline.dat", BaselinePoints(*s.baseline)))
            << " using 1:2 with points pt 6 ps 1.5 lc " << s.colour << " title "
            << GnuplotQuote(label + " baseline");
    }
    const SummaryStats& p = s.errors->position_m;
    t.rows.push_back({s.setting, s.kind, std::to_string(table->size()),
                      FormatNumber(p.median), FormatNumber(p.p90),
                      FormatNumber(p.p95), FormatNumber(base_median),
                      FormatDelta(p.median, base_median)});
    ++line;
  }
  if (line == 0) return canvas->Warn("no per-frame errors for " + group);
  canvas->AddPlot(
      name, "Position error CDF, " + group,
      "set title " + GnuplotQuote("Position error CDF: " + group) +
          " noenhanced\nset xlabel 'position error (m)'\n"
          "set ylabel 'fraction of ground-truth frames'\nset key bottom "
          "right noenhanced\nset logscale x\nset xrange [" +
          FormatNumber(std::pow(10.0, std::floor(std::log10(smallest))), 6) +
          ":*]\nset yrange [0:1]\nset grid\n" + plots.str() + "\n");
  canvas->document().Table(name, t);
}

bool TrajectoryFigure(ReportCanvas* canvas, const std::string& name,
                      const RunResult& run, const Baseline& baseline) {
  const fs::path errors = canvas->RunFile(run.files.errors_csv);
  const auto table = TryCsv(canvas, errors);
  if (!table) return false;
  const std::vector<TrajectorySeries> series =
      TrajectorySeriesOf(canvas, run, errors, *table);
  const auto [a, b] = PlaneAxes(*table);
  const std::string axes = GnuplotColumns(*table, "gt_", a, b);
  std::string plot = "plot " + GnuplotQuote(errors.string()) + " using " +
                     axes +
                     " with lines lw 2 lc rgb 'black' title 'ground truth'";
  ReportTable tails;
  tails.header = {"method", "t",    "position_m", "p95_m", "gt_x",
                  "gt_y",   "gt_z", "est_x",      "est_y", "est_z"};
  for (const TrajectorySeries& s : series) {
    plot += TrajectoryPlots(canvas, name, s, a, b);
    AppendTailRows(s, &tails);
  }
  canvas->AddPlot(
      name, "Top-down trajectory, " + run.id,
      "set title " +
          GnuplotQuote("Ground truth vs estimate (top-down): " + run.id) +
          " noenhanced\nset xlabel " + GnuplotQuote(AxisLabel(a, a, b)) +
          "\nset ylabel " + GnuplotQuote(AxisLabel(b, a, b)) +
          "\nset size ratio -1\nset datafile separator ','\n" +
          PlaneRanges(*table, a, b) +
          "set key noenhanced\nset grid\nset palette rgbformulae 33,13,10\n"
          "set cblabel 'position error (m)'\nset cbrange [0:*]\n" +
          plot + "\n");
  canvas->document().Paragraph(
      "Tail frames (circled: error above the method's p95) of each method, "
      "with their errors:");
  canvas->document().Table(name + "_tails", tails);
  ReportDocument& doc = canvas->document();
  doc.Paragraph("Numbers: " + canvas->Shown(errors) +
                " (t, ground truth and estimated positions, errors).");
  const RunResult* base = baseline.Find(run.id);
  if (!base) {
    doc.Paragraph("No baseline run " + run.id + " to compare with.");
    return true;
  }
  // A figure either run lacks (no errors) shows as "–".
  const auto delta = [&](auto field, int digits = 3) {
    const auto of = [&](const RunResult& r) -> std::optional<double> {
      if (!r.errors) return std::nullopt;
      return field(*r.errors);
    };
    return FormatDelta(of(run), of(*base), digits);
  };
  doc.Paragraph(
      "Change against the baseline run: median " +
      delta([](const ErrorSummary& e) { return e.position_m.median; }) +
      " m, max " +
      delta([](const ErrorSummary& e) { return e.position_m.max; }) +
      " m, coverage " +
      delta([](const ErrorSummary& e) { return e.coverage; }) +
      ", rotation median " +
      delta([](const ErrorSummary& e) { return e.rotation_deg.median; }, 2) +
      " deg.");
  return true;
}

void ErrorOverTimeFigure(ReportCanvas* canvas, const std::string& name,
                         const RunResult& run) {
  const fs::path errors = canvas->RunFile(run.files.errors_csv);
  if (!TryCsv(canvas, errors)) return;
  const fs::path diag = canvas->RunFile(run.files.diagnostics);
  const auto diagnostics = TryCsv(canvas, diag);
  std::string script =
      "set title " + GnuplotQuote("Error and tracking over time: " + run.id) +
      " noenhanced\nset xlabel 't (s)'\nset ylabel 'position error (m)'\n"
      "set yrange [0:*]\nset datafile separator ','\nset key noenhanced\n"
      "set grid\n";
  std::string plot =
      "plot " + GnuplotQuote(errors.string()) +
      " using 1:8 with linespoints pt 7 ps 0.3 lw 1 title 'position error (m)'";
  if (diagnostics && diagnostics->Has("t")) {
    const auto& cols = diagnostics->header();
    const auto index = [&](const std::string& c) {
      return std::to_string(std::find(cols.begin(), cols.end(), c) -
                            cols.begin() + 1);
    };
    int axis_uses = 0;
    for (const char* column : {"tracked", "inliers"}) {
      if (!diagnostics->Has(column)) continue;
      plot += ", " + GnuplotQuote(diag.string()) + " using " + index("t") +
              ":" + index(column) + " axes x1y2 with lines title " +
              GnuplotQuote(column);
      ++axis_uses;
    }
    if (axis_uses) {
      script += "set y2label 'points'\nset y2tics\nset ytics nomirror\n";
    } else {
      canvas->Warn(run.id + ": diagnostics have no tracked/inliers columns");
    }
  }
  canvas->AddPlot(name,
                  "Error, tracked points and inliers over time, " + run.id,
                  script + plot + "\n");
  if (diagnostics) {
    canvas->document().Paragraph("Numbers: " + canvas->Shown(diag) +
                                 " (vl-localize diagnostics).");
  }
}

void HeightOverTimeFigure(ReportCanvas* canvas, const std::string& name,
                          const RunResult& run) {
  const fs::path errors = canvas->RunFile(run.files.errors_csv);
  const auto table = TryCsv(canvas, errors);
  if (!table) return;
  // The range of both heights, at least 1 m (a flat route stays readable).
  double low = INFINITY, high = -INFINITY;
  for (const char* column : {"gt_z", "est_z"}) {
    for (double z : table->Values(column)) {
      if (!std::isfinite(z)) continue;
      low = std::min(low, z);
      high = std::max(high, z);
    }
  }
  if (!(low <= high)) low = high = 0.0;
  const double pad = std::max(0.05 * (high - low), 0.5);
  canvas->AddPlot(
      name, "Height over time, " + run.id,
      "set title " + GnuplotQuote("Height over time: " + run.id) +
          " noenhanced\nset xlabel 't (s)'\nset ylabel 'z (m)'\nset yrange [" +
          FormatGeneral(low - pad, 9) + ":" + FormatGeneral(high + pad, 9) +
          "]\n"
          "set datafile separator ','\nset key noenhanced\nset grid\nplot " +
          GnuplotQuote(errors.string()) +
          " using 1:4 with lines lw 2 lc rgb 'black' title 'ground truth', "
          "'' using 1:7 with points pt 7 ps 0.4 lc rgb 'red' title "
          "'estimate'\n");
  canvas->document().Paragraph("Numbers: " + canvas->Shown(errors) +
                               " (t, gt_z, est_z).");
}

void LatencyHistogramFigure(ReportCanvas* canvas, const std::string& name,
                            const RunResult& run) {
  const auto diagnostics =
      TryCsv(canvas, canvas->RunFile(run.files.diagnostics));
  if (!diagnostics || !diagnostics->Has("latency_ms")) return;
  std::vector<double> latency;
  for (double v : diagnostics->Values("latency_ms")) {
    if (std::isfinite(v)) latency.push_back(v);
  }
  if (latency.empty()) return;
  const auto [low, high] = std::minmax_element(latency.begin(), latency.end());
  // 20 bins over the range, at least 1 ms wide, starting on a whole ms.
  const double start = std::floor(*low);
  const double width = std::max(1.0, std::ceil((*high - start) / 20.0));
  const int bins = static_cast<int>((*high - start) / width) + 1;
  std::vector<int> count(bins, 0);
  for (double v : latency) ++count[static_cast<int>((v - start) / width)];
  CsvWriter csv({"from_ms", "to_ms", "frames"});
  std::ostringstream data;
  data << "# bin_centre_ms frames\n";
  for (int i = 0; i < bins; ++i) {
    const double from = start + i * width;
    csv.AddRow({FormatGeneral(from, 9), FormatGeneral(from + width, 9),
                std::to_string(count[i])});
    data << from + width / 2 << ' ' << count[i] << '\n';
  }
  csv.Write(canvas->document().assets() / (name + ".csv"));
  canvas->AddPlot(
      name, "Latency histogram, " + run.id,
      "set title " +
          GnuplotQuote("Latency (frame arrival to pose): " + run.id) +
          " noenhanced\nset xlabel 'latency (ms)'\nset ylabel 'frames'\n"
          "set style fill solid 0.6\nset boxwidth " +
          FormatGeneral(width, 9) + "\nset yrange [0:*]\nset grid\nplot " +
          GnuplotQuote(canvas->plotter().WriteData(name + ".dat", data.str())) +
          " using 1:2 with boxes lc rgb '#4060a0' notitle\n");
  canvas->document().Paragraph("Numbers: report/" + name + ".csv (" +
                               std::to_string(latency.size()) +
                               " frames with a latency).");
}

void RotationCdfFigure(ReportCanvas* canvas, const std::string& name,
                       const std::string& group,
                       const std::vector<const RunResult*>& runs) {
  std::ostringstream plots;
  ReportTable t;
  t.header = {"run", "frames", "median deg", "p90 deg", "p95 deg"};
  int line = 0;
  for (const RunResult* run : runs) {
    const auto table = TryCsv(canvas, canvas->RunFile(run->files.errors_csv));
    if (!table || !run->errors || !table->Has("rotation_deg")) continue;
    std::vector<double> errors;
    for (double v : table->Values("rotation_deg")) {
      if (std::isfinite(v)) errors.push_back(v);
    }
    if (errors.empty()) continue;
    const int total = std::max<int>(run->errors->gt_frames, table->size());
    std::ostringstream data;
    data << "# rotation_deg fraction_of_gt_frames\n0 0\n";
    for (const auto& [e, f] : ErrorCdf(errors, total)) {
      data << e << ' ' << f << '\n';
    }
    const std::string id = name + "_" + std::to_string(line);
    plots << (line ? kNextPlot : "plot ")
          << GnuplotQuote(canvas->plotter().WriteData(id + ".dat", data.str()))
          << " using 1:2 with steps lw 2 lc " << line + 1 << " title "
          << GnuplotQuote(SettingLabel(run->settings));
    const SummaryStats s = Summarize(errors);
    t.rows.push_back({run->id, std::to_string(errors.size()),
                      FormatNumber(s.median, 2), FormatNumber(s.p90, 2),
                      FormatNumber(s.p95, 2)});
    ++line;
  }
  if (line == 0) return canvas->Warn("no rotation errors for " + group);
  canvas->AddPlot(name, "Rotation error CDF, " + group,
                  "set title " + GnuplotQuote("Rotation error CDF: " + group) +
                      " noenhanced\nset xlabel 'rotation error (deg)'\n"
                      "set ylabel 'fraction of ground-truth frames'\n"
                      "set key bottom right noenhanced\nset yrange [0:1]\n"
                      "set grid\n" +
                      plots.str() + "\n");
  canvas->document().Table(name, t);
}

namespace {

// Position thresholds of the recall curves: 1 cm to 10 m, four a decade,
// and the runs' own thresholds and bins' metres.
std::vector<double> RecallThresholds(
    const std::vector<const RunResult*>& runs) {
  std::set<double> thresholds;
  for (int k = 0; k <= 12; ++k) thresholds.insert(0.01 * std::pow(10, k / 4.0));
  for (const RunResult* run : runs) {
    if (!run->errors) continue;
    for (const ThresholdFraction& w : run->errors->within) {
      thresholds.insert(w.threshold_m);
    }
    for (const BinFraction& b : run->errors->bins) {
      thresholds.insert(b.bin.position_m);
    }
  }
  return {thresholds.begin(), thresholds.end()};
}

}  // namespace

void RecallFigure(ReportCanvas* canvas, const std::string& name,
                  const std::string& group,
                  const std::vector<const RunResult*>& runs) {
  const std::vector<double> thresholds = RecallThresholds(runs);
  std::vector<std::string> header = {"threshold_m"};
  std::vector<std::vector<double>> recall;  // Per run, per threshold.
  std::ostringstream plots;
  for (const RunResult* run : runs) {
    const auto table = TryCsv(canvas, canvas->RunFile(run->files.errors_csv));
    if (!table || !run->errors) continue;
    const std::vector<double>& errors = table->Values("position_m");
    const int total = std::max<int>(run->errors->gt_frames, table->size());
    std::vector<double> fractions;
    for (double m : thresholds) {
      const auto within = std::count_if(errors.begin(), errors.end(),
                                        [m](double e) { return e <= m; });
      fractions.push_back(total > 0 ? double(within) / total : 0.0);
    }
    const int line = static_cast<int>(recall.size());
    const std::string id = name + "_" + std::to_string(line);
    std::ostringstream curve, bins;
    curve << "# threshold_m fraction_of_gt_frames\n";
    for (std::size_t i = 0; i < thresholds.size(); ++i) {
      curve << thresholds[i] << ' ' << fractions[i] << '\n';
    }
    bins << "# bin_m bin_deg fraction_of_gt_frames\n";
    for (const BinFraction& b : run->errors->bins) {
      bins << b.bin.position_m << ' ' << b.bin.rotation_deg << ' ' << b.fraction
           << '\n';
    }
    const std::string label = SettingLabel(run->settings);
    plots << (line ? kNextPlot : "plot ")
          << GnuplotQuote(canvas->plotter().WriteData(id + ".dat", curve.str()))
          << " using 1:2 with linespoints pt 7 ps 0.6 lw 2 lc " << line + 1
          << " title " << GnuplotQuote(label);
    if (!run->errors->bins.empty()) {
      plots << kNextPlot
            << GnuplotQuote(
                   canvas->plotter().WriteData(id + "_bins.dat", bins.str()))
            << " using 1:3 with points pt 6 ps 1.8 lc " << line + 1 << " title "
            << GnuplotQuote(label + " m/deg bins");
    }
    header.push_back(run->id);
    recall.push_back(std::move(fractions));
  }
  if (recall.empty()) return canvas->Warn("no per-frame errors for " + group);
  CsvWriter csv(header);
  for (std::size_t i = 0; i < thresholds.size(); ++i) {
    std::vector<std::string> row = {FormatGeneral(thresholds[i], 9)};
    for (const auto& r : recall) row.push_back(FormatGeneral(r[i], 9));
    csv.AddRow(row);
  }
  csv.Write(canvas->document().assets() / (name + ".csv"));
  canvas->AddPlot(name, "Recall against threshold, " + group,
                  "set title " +
                      GnuplotQuote("Recall against threshold: " + group) +
                      " noenhanced\nset xlabel 'position threshold (m)'\n"
                      "set ylabel 'fraction of ground-truth frames'\n"
                      "set key top left noenhanced\nset logscale x\n"
                      "set yrange [0:1]\nset grid\n" +
                      plots.str() + "\n");
  canvas->document().Paragraph(
      "Numbers: report/" + name +
      ".csv (fraction of ground-truth frames within each threshold, a column "
      "per run); circles: the (metres, degrees) bins, position and rotation "
      "both within.");
}

void SettingsBoxFigure(ReportCanvas* canvas, const std::string& name,
                       const std::string& group,
                       const std::vector<const RunResult*>& runs) {
  std::vector<std::string> labels;  // In run order.
  std::map<std::string, std::vector<double>> errors;
  std::map<std::string, int> run_count;
  for (const RunResult* run : runs) {
    const auto table = TryCsv(canvas, canvas->RunFile(run->files.errors_csv));
    if (!table) continue;
    const std::string label = SettingLabel(run->settings);
    if (!errors.count(label)) labels.push_back(label);
    std::vector<double>& e = errors[label];
    for (double v : table->Values("position_m")) {
      if (std::isfinite(v)) e.push_back(v);
    }
    ++run_count[label];
  }
  ReportTable t;
  t.header = {"setting", "runs",     "frames", "p5 m",
              "p25 m",   "median m", "p75 m",  "p95 m"};
  std::ostringstream data, tics;
  data << "# index p5 p25 median p75 p95\n";
  int index = 0;
  for (const std::string& label : labels) {
    const std::vector<double>& e = errors[label];
    if (e.empty()) continue;
    std::vector<std::string> row = {label, std::to_string(run_count[label]),
                                    std::to_string(e.size())};
    data << index;
    for (double q : {0.05, 0.25, 0.5, 0.75, 0.95}) {
      data << ' ' << Percentile(e, q);
      row.push_back(FormatNumber(Percentile(e, q)));
    }
    data << '\n';
    tics << (index ? ", " : "") << GnuplotQuote(label) << ' ' << index;
    t.rows.push_back(row);
    ++index;
  }
  if (index == 0) return canvas->Warn("no per-frame errors for " + group);
  const std::string dat = GnuplotQuote(
      canvas->plotter().WriteData(name + ".dat", data.str()).string());
  canvas->AddPlot(
      name, "Position error per setting, " + group,
      "set title " + GnuplotQuote("Position error per setting: " + group) +
          " noenhanced\nset ylabel 'position error (m)'\n"
          "set xtics (" +
          tics.str() +
          ") noenhanced rotate by -20\n"
          "set xrange [-0.6:" +
          std::to_string(index) +
          "-0.4]\n"
          "set yrange [0:*]\nset offsets 0, 0, graph 0.05, 0\n"
          "set style fill solid 0.3\nset boxwidth 0.5\nset grid y\nplot " +
          dat +
          " using 1:3:2:6:5 with candlesticks whiskerbars lc rgb '#4060a0' "
          "title 'p5, p25, p75, p95', " +
          dat +
          " using 1:4:4:4:4 with candlesticks lw 2 lc rgb 'black' title "
          "'median'\n");
  canvas->document().Table(name, t);
}

void PointsKeptFigure(ReportCanvas* canvas, const BuildsByDataset& builds) {
  std::ostringstream plots;
  int series = 0, hist_series = 0;
  for (const auto& [dataset, by_setting] : builds) {
    std::ostringstream out;
    out << "# min_frames points\n";
    std::set<int> plotted;
    for (const auto& [setting, b] : by_setting) {
      // One point per threshold: the descriptor modes are separate builds
      // of about the same points.
      if (plotted.insert(setting.first).second) {
        out << setting.first << ' ' << b.points.value_or(NAN) << '\n';
      }
    }
    plots << (series ? ", " : "plot ")
          << GnuplotQuote(canvas->plotter().WriteData(
                 "points_" + std::to_string(series) + ".dat", out.str()))
          << " using 1:2 with linespoints lw 2 pt 7 title "
          << GnuplotQuote(dataset);
    ++series;
    // Points a min-frames threshold k would keep: those seen >= k times,
    // from the uncompressed model's histogram.
    const std::vector<double>& hist =
        by_setting.begin()->second.observations_histogram;
    if (hist.empty()) continue;
    std::vector<double> kept_by_k(hist.size());
    double kept = 0;
    for (std::size_t k = hist.size(); k-- > 0;) kept_by_k[k] = kept += hist[k];
    std::ostringstream kout;
    kout << "# min_frames points_kept (from the observations histogram)\n";
    for (std::size_t k = 0; k < kept_by_k.size(); ++k) {
      kout << k << ' ' << kept_by_k[k] << '\n';
    }
    plots << ", "
          << GnuplotQuote(canvas->plotter().WriteData(
                 "points_hist_" + std::to_string(hist_series++) + ".dat",
                 kout.str()))
          << " using 1:2 with steps lw 1 dt 2 title "
          << GnuplotQuote(dataset + " (histogram, before filtering)");
  }
  canvas->AddPlot("points_kept", "Points kept per min-frames threshold",
                  "set title 'Points kept per min-frames threshold'\n"
                  "set xlabel 'min frames'\nset ylabel 'points'\nset grid\n"
                  "set key noenhanced\n" +
                      plots.str() + "\n");
}

void ObservationsFigure(ReportCanvas* canvas, const BuildsByDataset& builds) {
  std::ostringstream plots;
  int series = 0;
  for (const auto& [dataset, by_setting] : builds) {
    const std::vector<double>& hist =
        by_setting.begin()->second.observations_histogram;
    if (hist.empty()) continue;
    double total = 0;
    for (double v : hist) total += v;
    std::ostringstream out;
    out << "# observations fraction_of_points_with_at_most_that_many\n";
    double cumulative = 0;
    for (std::size_t k = 0; k < hist.size(); ++k) {
      cumulative += hist[k];
      out << k << ' ' << (total > 0 ? cumulative / total : 0) << '\n';
    }
    plots << (series ? ", " : "plot ")
          << GnuplotQuote(canvas->plotter().WriteData(
                 "observations_" + std::to_string(series) + ".dat", out.str()))
          << " using 1:2 with steps lw 2 title " << GnuplotQuote(dataset);
    ++series;
  }
  if (series == 0) {
    canvas->document().Paragraph(
        "The build reports have no observations_histogram, so the "
        "observations-per-point CDF is left out.");
    return;
  }
  canvas->AddPlot("observations_cdf", "Observations per point (CDF)",
                  "set title 'Observations per point'\nset xlabel "
                  "'observations'\nset ylabel 'fraction of points'\n"
                  "set yrange [0:1]\nset grid\nset key noenhanced bottom "
                  "right\n" +
                      plots.str() + "\n");
}

void StorageFigure(ReportCanvas* canvas,
                   const std::vector<const RunResult*>& runs) {
  std::map<std::string, std::ostringstream> series;  // By dataset/query.
  for (const RunResult* run : runs) {
    if (!run->model_bytes || !run->errors) continue;
    series[run->dataset + "/" + run->query]
        << *run->model_bytes / 1e6 << ' ' << run->errors->position_m.median
        << ' ' << CompressionName(run->settings.compression) << '\n';
  }
  if (series.empty()) return;
  std::ostringstream plots;
  int i = 0;
  for (const auto& [key, data] : series) {
    plots << (i ? ", " : "plot ")
          << GnuplotQuote(canvas->plotter().WriteData(
                 "storage_" + std::to_string(i) + ".dat",
                 "# model_MB median_m compression\n" + data.str()))
          << " using 1:2 with points pt 7 ps 1.5 title " << GnuplotQuote(key)
          << ", '' using 1:2:3 with labels offset 1,1 notitle";
    ++i;
  }
  canvas->AddPlot("storage", "Model size vs accuracy",
                  "set title 'Model size vs median position error'\n"
                  "set xlabel 'model size (MB)'\nset ylabel 'median position "
                  "error (m)'\nset xrange [0:*]\nset yrange [0:*]\nset grid\n"
                  "set key noenhanced\n" +
                      plots.str() + "\n");
}

}  // namespace vl
