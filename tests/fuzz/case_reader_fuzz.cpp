// libFuzzer target for the case reader: any bytes as a case file must end in a Case or an InputError, never a
// crash, a hang or another exception. Built by -DMPS_FUZZ=ON with clang (tools/fuzz), seeded with cases/.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "mps/core/error.hpp"
#include "mps/io/case.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    // a case in a folder that has no series files: a motion's series is then refused as missing
    mps::load_case_text(text, std::filesystem::path("/nonexistent-mps-fuzz/case.toml"), {});
  } catch (const mps::InputError&) {
  }
  return 0;
}
