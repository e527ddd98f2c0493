// The scenario reader (taws plan's input); it resolves paths but opens no file.
#include "fuzz/FuzzSupport.h"
#include "taws/scenario/Scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taws;
  fuzz::expect_clean([&] { parse_scenario(fuzz::bytes(data, size), "fuzz/scenario.yaml"); });
  return 0;
}
