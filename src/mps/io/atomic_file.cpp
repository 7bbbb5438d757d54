#include "mps/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include <fstream>
#include <stdexcept>

namespace mps {

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();  // a full disk shows here, when the buffer goes out
    if (!out) {
      const int error = errno;
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw std::runtime_error(fmt::format("cannot write {}: {}", path.string(), std::strerror(error)));
    }
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace mps
