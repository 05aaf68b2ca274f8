#pragma once
// Warnings and informational messages for the user, on stderr.

#include <string>

namespace lanes {

/// Prints "lanes: warning: <message>" to stderr unless warnings are silenced.
void Warn(const std::string& message);
/// Silences (or re-enables) Warn(); --quiet sets it.
void SetWarningsEnabled(bool enabled);
/// Number of warnings issued so far (tests use it).
int WarningCount();

}  // namespace lanes
