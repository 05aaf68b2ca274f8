#include "core/input_recorder.h"

#include <xxhash.h>

#include <algorithm>
#include <atomic>

#include "core/mapped_file.h"

namespace lanes {
namespace {

// The recorders alive in this process. Global rather than per thread: meshes and images may
// be read on worker threads while the recorder lives on the loading thread.
std::mutex g_registry_mutex;
std::vector<InputRecorder*> g_recorders;
std::atomic<int> g_recorder_count{0};

// No real input is refused for size here; the readers have their own limits.
constexpr size_t kMaxRecordedFileBytes = size_t(1) << 40;

}  // namespace

InputRecorder::InputRecorder() {
  std::lock_guard lock(g_registry_mutex);
  g_recorders.push_back(this);
  g_recorder_count.fetch_add(1);
}

InputRecorder::~InputRecorder() {
  std::lock_guard lock(g_registry_mutex);
  g_recorders.erase(std::find(g_recorders.begin(), g_recorders.end(), this));
  g_recorder_count.fetch_sub(1);
}

void InputRecorder::RecordBytes(std::string_view bytes) {
  if (g_recorder_count.load() == 0) return;
  const uint64_t h = XXH3_64bits(bytes.data(), bytes.size());
  std::lock_guard lock(g_registry_mutex);
  for (InputRecorder* r : g_recorders) r->Add(h);
}

void InputRecorder::RecordFile(const std::string& path) {
  if (g_recorder_count.load() == 0) return;
  const MappedFile file(path, kMaxRecordedFileBytes, "input file");
  RecordBytes(file.text());
}

void InputRecorder::Add(uint64_t file_hash) {
  std::lock_guard lock(mutex_);
  file_hashes_.push_back(file_hash);
}

uint64_t InputRecorder::Hash() const {
  std::vector<uint64_t> sorted;
  {
    std::lock_guard lock(mutex_);
    sorted = file_hashes_;
  }
  std::sort(sorted.begin(), sorted.end());
  // Little-endian bytes, so the hash does not depend on the machine's byte order.
  std::vector<unsigned char> bytes(sorted.size() * 8);
  for (size_t i = 0; i < sorted.size(); ++i)
    for (int b = 0; b < 8; ++b) bytes[8 * i + b] = static_cast<unsigned char>(sorted[i] >> (8 * b));
  return XXH3_64bits(bytes.data(), bytes.size());
}

size_t InputRecorder::file_count() const {
  std::lock_guard lock(mutex_);
  return file_hashes_.size();
}

}  // namespace lanes
