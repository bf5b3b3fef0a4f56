// libFuzzer entry point for enrich::fuzz::scene_one (harness.hpp).
#include "harness.hpp"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  enrich::fuzz::scene_one({reinterpret_cast<const char*>(data), size});
  return 0;
}
