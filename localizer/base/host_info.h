#pragma once

#include <string>

namespace vl {

// Where a process runs, for telling timings apart: on a cluster, runs of
// one sweep may land on nodes with different processors.

// This machine's host name; "unknown" if it cannot be read.
std::string HostName();

// The processor's model as the kernel names it (/proc/cpuinfo "model name",
// e.g. "Intel(R) Xeon(R) Gold 6130 CPU @ 2.10GHz"); "unknown" where it does
// not say.
std::string CpuModel();

}  // namespace vl
