#pragma once
// Helpers shared by the tests: temporary directories, files, running the lanes binary.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace lanes::testing {

/// A fresh directory under the system temp dir, removed when the object goes away.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("lanes-") + (info ? info->test_suite_name() + std::string("-") + info->name() : "t");
    for (char& c : name) c = c == '/' ? '_' : c;  // parameterised tests: "Suite/Test/param"
    path_ = std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// Result of running a command: exit status and everything it printed on stdout and stderr.
struct CommandResult {
  int status = -1;
  std::string output;
};

/// Runs the lanes binary with the given argument string (shell syntax), capturing output.
/// `prefix` goes before the binary (environment assignments, a `timeout`).
inline CommandResult RunLanesBinary(const std::string& arguments, const std::string& prefix = "") {
  std::string command = prefix + "'" + LANES_BINARY + "' " + arguments + " 2>&1";
  CommandResult r;
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int raw = ::pclose(p);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  return r;
}

/// A unit square (two triangles) in the z = 0 plane, as OBJ text.
inline const char* kQuadObj = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n";

}  // namespace lanes::testing
