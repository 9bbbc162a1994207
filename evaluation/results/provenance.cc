#include "evaluation/results/provenance.h"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <string>
#include <thread>

#include "localizer/base/process.h"

namespace vl {

Provenance CurrentProvenance(const std::filesystem::path& source_dir) {
  Provenance p;
  ProcessOptions git;
  git.argv = {"git", "-C", source_dir.string(), "rev-parse", "HEAD"};
  git.capture_stdout = true;
  git.capture_stderr = true;
  git.timeout_s = 10.0;
  const ProcessResult r = RunProcess(git);
  if (r.ok()) {
    p.commit = r.stdout_text.substr(0, r.stdout_text.find_first_of(" \n"));
  }
  const std::time_t now =
      std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char date[32];
  std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%SZ", &utc);
  p.date = date;
  char host[256] = {};
  if (gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  p.machine = std::string(host[0] ? host : "unknown") + " (" +
              std::to_string(std::thread::hardware_concurrency()) + " cpus)";
  return p;
}

}  // namespace vl
