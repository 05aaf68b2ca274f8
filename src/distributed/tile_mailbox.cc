#include "distributed/tile_mailbox.h"

#include <utility>

namespace lanes {

void TileMailbox::Give(int index) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    waiting_.push_back(index);
  }
  given_.notify_one();
}

void TileMailbox::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  given_.notify_all();
}

int TileMailbox::Take() {
  std::unique_lock<std::mutex> lock(mutex_);
  given_.wait(lock, [&] { return !waiting_.empty() || closed_; });
  if (waiting_.empty()) return -1;
  const int index = waiting_.front();
  waiting_.pop_front();
  ++rendering_;
  return index;
}

void TileMailbox::Done(std::vector<std::byte> bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  --rendering_;
  if (!bytes.empty()) outgoing_.push_back(std::move(bytes));
}

void TileMailbox::Fail(const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (failure_.empty()) failure_ = message.empty() ? "unknown error" : message;
}

std::vector<std::vector<std::byte>> TileMailbox::TakeOutgoing() {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(outgoing_, {});
}

int TileMailbox::held() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return int(waiting_.size()) + rendering_;
}

bool TileMailbox::idle() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return waiting_.empty() && rendering_ == 0 && outgoing_.empty();
}

std::string TileMailbox::failure() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return failure_;
}

}  // namespace lanes
