#pragma once
// The `lanes` command line.

namespace lanes {

/// Runs the command line; returns the process exit status (0 ok, 1 bad input or failure,
/// 2 usage error, 130 interrupted).
int RunLanes(int argc, char** argv);

/// Inside a catch block: prints the exception in flight as the command line reports errors
/// (a usage error with the usage text) and returns its exit status (2 usage, 1 otherwise; a
/// QuietExit's own status, printing nothing).
int ReportCurrentError();

}  // namespace lanes
