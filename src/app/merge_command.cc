// `lanes merge OUT.exr PART.exr...`: a render farm's crops (lanes render --crop) back into the
// frame, refused unless they are of one render and cover it exactly (io/frame_merge.h).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/arguments.h"
#include "app/commands.h"
#include "io/frame_merge.h"
#include "io/image_io.h"

namespace lanes {

int RunMergeCommand(const std::vector<std::string>& args) {
  std::string output;
  std::vector<std::string> inputs;
  bool quiet = false;
  for (const std::string& a : args) {
    if (a == "--quiet" || a == "-q") quiet = true;
    else if (!a.empty() && a[0] == '-') throw UsageError{"unknown option '" + a + "'"};
    else if (output.empty()) output = a;
    else inputs.push_back(a);
  }
  if (output.empty()) throw UsageError{"merge: no output file given"};
  std::filesystem::path png = output;
  if (png.extension() != ".exr" && png.extension() != ".EXR")
    throw UsageError{"merge: the output '" + output + "' must be an .exr file (the PNG goes beside it)"};
  if (inputs.empty()) throw UsageError{"merge: no part files given"};
  png.replace_extension(".png");

  std::vector<FramePart> parts;
  parts.reserve(inputs.size());
  for (const std::string& path : inputs) parts.push_back({path, ReadExrImage(path)});
  const ExrImage frame = MergeFrameParts(parts);
  WriteImagePair(output, png.string(), frame.image, frame.layers, frame.header);
  if (!quiet)
    std::printf("merged   %zu part%s into %dx%d: %s, %s\n", parts.size(), parts.size() == 1 ? "" : "s",
                frame.image.width, frame.image.height, output.c_str(), png.string().c_str());
  return 0;
}

}  // namespace lanes
