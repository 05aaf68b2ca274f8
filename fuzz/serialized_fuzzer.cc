// libFuzzer entry point for FuzzSerialized (fuzz/fuzz_targets.h); built with -DLANES_FUZZ=ON.

#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lanes::fuzz::FuzzSerialized({data, size});
  return 0;
}
