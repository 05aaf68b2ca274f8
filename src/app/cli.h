#pragma once
// The `lanes` command line.

namespace lanes {

/// Runs the command line; returns the process exit status (0 ok, 1 bad input or failure,
/// 2 usage error, 130 interrupted).
int RunLanes(int argc, char** argv);

}  // namespace lanes
