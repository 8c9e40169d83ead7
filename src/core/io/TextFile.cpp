#include "io/TextFile.h"

#include <fstream>

namespace hepatica::io {

void writeBinaryFile(const std::string& path, const void* data, std::size_t size, const WriteOptions& options) {
  detail::AtomicWrite write(path, options);
  {
    std::ofstream out(write.tempPath(), std::ios::binary);
    out.write(static_cast<const char*>(data), std::streamsize(size));
    if (!out) throw IOError(path, "could not write");
  }
  write.commit();
}

void writeTextFile(const std::string& path, const std::string& text, const WriteOptions& options) {
  writeBinaryFile(path, text.data(), text.size(), options);
}

} // namespace hepatica::io
