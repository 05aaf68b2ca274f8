// libFuzzer entry point for FuzzPly (fuzz/fuzz_targets.h); built with -DLANES_FUZZ=ON.

#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lanes::fuzz::FuzzPly({data, size});
  return 0;
}
