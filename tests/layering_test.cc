// The layers of docs/architecture.md, checked on the sources: a layer includes only its own
// headers and those of the layers below it, and a folder's private headers (`-inl.h`,
// `_internal.h`, `_impl.h`) are included only from that folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace lanes {
namespace {

namespace fs = std::filesystem;

/// The layer a repository-relative path belongs to ("core", "simd", ..., "tests").
std::string LayerOf(const std::string& path) {
  const std::string top = path.substr(0, path.find('/'));
  if (top == "src") {
    const std::string rest = path.substr(4);
    return rest.substr(0, rest.find('/'));
  }
  return top;
}

/// The folder a repository-relative path sits in.
std::string FolderOf(const std::string& path) { return fs::path(path).parent_path().string(); }

/// What each layer may include besides itself (the transitive closure, spelled out).
const std::map<std::string, std::set<std::string>>& Allowed() {
  static const std::map<std::string, std::set<std::string>> allowed = [] {
    std::map<std::string, std::set<std::string>> a;
    a["core"] = {};
    a["simd"] = {"core"};
    a["geometry"] = {"core"};
    a["io"] = {"core"};
    a["scene"] = {"core"};
    a["accel"] = {"core", "simd", "geometry"};
    a["render"] = {"core", "simd", "geometry", "accel", "io", "scene"};
    a["harness"] = a["render"];
    a["harness"].insert("render");
    // One rank's side of an MPI job: above render, beside harness, below app.
    a["distributed"] = a["render"];
    a["distributed"].insert("render");
    a["app"] = a["harness"];
    a["app"].insert({"harness", "distributed"});
    for (const char* top : {"bench", "fuzz"}) a[top] = a["harness"], a[top].insert("harness");
    a["bench"].insert("distributed");  // the MPI ping-pong starts MPI as lanes does
    a["tests"] = a["app"];
    a["tests"].insert({"app", "fuzz"});
    a["scenes"] = {"core"};
    return a;
  }();
  return allowed;
}

/// The folder an included path ("core/vec.h", "simd/splat.h") lives in, repository-relative.
std::string IncludedPath(const std::string& include) {
  for (const char* top : {"simd/", "bench/", "fuzz/", "tests/"})
    if (include.rfind(top, 0) == 0) return include;
  return "src/" + include;
}

bool IsPrivateHeader(const std::string& include) {
  const std::string name = fs::path(include).filename().string();
  for (const char* suffix : {"-inl.h", "_internal.h", "_impl.h"}) {
    const std::string s = suffix;
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) return true;
  }
  return false;
}

struct Include {
  std::string file;  ///< repository-relative
  int line;
  std::string target;  ///< as written, e.g. "accel/accel.h"
};

std::vector<Include> ProjectIncludes() {
  const fs::path root = LANES_SOURCE_DIR;
  const std::regex quoted(R"(^\s*#\s*include\s+"([^"]+)\")");
  std::vector<Include> out;
  for (const char* top : {"src", "simd", "bench", "fuzz", "tests", "scenes"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cc" && ext != ".cpp")) continue;
      std::ifstream in(entry.path());
      std::string text;
      int line = 0;
      while (std::getline(in, text)) {
        ++line;
        std::smatch m;
        if (std::regex_search(text, m, quoted))
          out.push_back({fs::relative(entry.path(), root).string(), line, m[1].str()});
      }
    }
  }
  return out;
}

TEST(Layering, SourcesAreFound) {
  // Guards the other tests against passing on an empty scan.
  const std::vector<Include> includes = ProjectIncludes();
  EXPECT_GT(includes.size(), 500u);
  bool saw_simd = false;
  for (const Include& i : includes) saw_simd |= LayerOf(i.file) == "simd";
  EXPECT_TRUE(saw_simd);
}

TEST(Layering, IncludesGoOnlyDownward) {
  const fs::path root = LANES_SOURCE_DIR;
  for (const Include& i : ProjectIncludes()) {
    const std::string from = LayerOf(i.file);
    const std::string included = IncludedPath(i.target);
    if (!fs::exists(root / included)) continue;  // a header beside the file (tests' own helpers)
    const std::string to = LayerOf(included);
    if (to == from) continue;
    const auto allowed = Allowed().find(from);
    ASSERT_NE(allowed, Allowed().end()) << i.file << ": no layer rule for '" << from << "'";
    EXPECT_TRUE(allowed->second.count(to))
        << i.file << ":" << i.line << " includes \"" << i.target << "\": layer " << from << " may not include "
        << to << " (docs/architecture.md, Layers)";
  }
}

TEST(Layering, PrivateHeadersStayInTheirFolder) {
  for (const Include& i : ProjectIncludes()) {
    if (!IsPrivateHeader(i.target)) continue;
    EXPECT_EQ(FolderOf(IncludedPath(i.target)), FolderOf(i.file))
        << i.file << ":" << i.line << " includes the private header \"" << i.target << "\"";
  }
}

}  // namespace
}  // namespace lanes
