#pragma once

#include <filesystem>
#include <vector>

namespace vl {

struct SiteOutput {
  std::filesystem::path index;  // SITE/index.html.
  int reports = 0;              // Reports published.
};

// vl-bench publish: a static site of vl-bench reports, so that a team can
// host its CI's history. Each DIR holds a vl-bench output (results.json and
// its report.html, report.md, report/); it is copied to
// SITE/<scenario>/<date>_<commit>/ (results.json's provenance names it).
// SITE/index.html lists the reports of each scenario, newest first, and the
// trend of its key figures across them (the metric table's entries with a
// baseline delta, per dataset and query: the median over that report's
// runs), with the numbers in SITE/<scenario>/trend.csv. Publishing more
// reports into an existing SITE adds to it. Throws FileError for a DIR
// without results.json and for a SITE that cannot be written.
SiteOutput PublishSite(const std::vector<std::filesystem::path>& report_dirs,
                       const std::filesystem::path& site_dir);

}  // namespace vl
