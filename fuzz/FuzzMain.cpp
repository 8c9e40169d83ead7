// libFuzzer entry point; HEPATICA_FUZZ_TARGET names the target (see FuzzTargets.cpp).
#include <cstdlib>

#include "FuzzTargets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const hepatica::fuzz::Target* target = hepatica::fuzz::findTarget(HEPATICA_FUZZ_TARGET);
  if (!target) std::abort();
  return target->run(*target, data, size);
}
