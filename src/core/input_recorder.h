#pragma once
// The files a scene load read, as a hash of their bytes. The loaders deep down (the XML
// reader, the OBJ loader, the image readers) report what they read through the static
// Record* calls; whoever wants the hash (the scene loader) holds an InputRecorder for the
// duration of the load. With no recorder alive the calls cost one atomic load and hash nothing.
// Only what is read from a file is reported (ReadSceneFile, LoadObj, ReadExr, ReadPng), not
// text handed to a parser (ParseSceneText, LoadObjText): whoever got those bytes from a file,
// or from another process, reports them with RecordBytes.

#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace lanes {

class InputRecorder {
 public:
  /// Starts collecting: every file reported from now on, on any thread, until destruction.
  /// Recorders nest; a report reaches every recorder alive at the time.
  InputRecorder();
  ~InputRecorder();
  InputRecorder(const InputRecorder&) = delete;
  InputRecorder& operator=(const InputRecorder&) = delete;

  /// Reports the whole content of one input file (already in memory). Thread-safe.
  static void RecordBytes(std::string_view bytes);
  /// Reports the file at path by mapping and hashing it, for readers that open files
  /// themselves (OpenEXR, libpng). Does nothing when no recorder is alive. Throws Error
  /// naming the file if it cannot be read.
  static void RecordFile(const std::string& path);

  /// A 64-bit hash of the multiset of file contents reported so far: independent of their
  /// order, their paths and the threads that read them (XXH3-64 of each file, then XXH3-64 of
  /// the sorted list).
  uint64_t Hash() const;
  /// How many files were reported.
  size_t file_count() const;

 private:
  void Add(uint64_t file_hash);

  mutable std::mutex mutex_;
  std::vector<uint64_t> file_hashes_;
};

}  // namespace lanes
