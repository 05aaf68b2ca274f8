#pragma once
// Helpers shared by the tests: temporary directories, files, running the lanes binary, error
// messages and silenced warnings.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/log.h"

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

/// Writes `text` to `path` as it is (binary).
inline void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// The whole of `path`, byte for byte ("" if it cannot be read).
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The message of the lanes::Error that `f` throws, or "" if it returns.
inline std::string ErrorMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// `f` must throw a lanes::Error whose message starts with `prefix` and contains `phrase`.
inline void ExpectErrorWith(const std::function<void()>& f, const std::string& prefix, const std::string& phrase) {
  EXPECT_THROW(
      {
        try {
          f();
        } catch (const Error& e) {
          const std::string message = e.what();
          EXPECT_EQ(message.rfind(prefix, 0), 0u) << "expected prefix " << prefix << "\n  got " << message;
          EXPECT_NE(message.find(phrase), std::string::npos) << "expected phrase " << phrase << "\n  got " << message;
          throw;
        }
      },
      Error);
}

/// Silences warnings for its scope; they are still counted, so tests can check them quietly.
class QuietWarnings {
 public:
  QuietWarnings() { SetWarningsEnabled(false); }
  ~QuietWarnings() { SetWarningsEnabled(true); }
};

/// Result of running a command: exit status and everything it printed on stdout and stderr.
struct CommandResult {
  int status = -1;
  std::string output;
};

/// Runs a shell command line, capturing what it prints on stdout and stderr.
inline CommandResult RunCommand(const std::string& command) {
  CommandResult r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int raw = ::pclose(p);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  return r;
}

/// Runs the lanes binary with the given argument string (shell syntax), capturing output.
/// `prefix` goes before the binary (environment assignments, a `timeout`, mpirun).
inline CommandResult RunLanesBinary(const std::string& arguments, const std::string& prefix = "") {
  return RunCommand(prefix + "'" + LANES_BINARY + "' " + arguments);
}

/// A unit square (two triangles) in the z = 0 plane, as OBJ text.
inline const char* kQuadObj = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n";

}  // namespace lanes::testing
