#include "io/TextFile.h"

#include <fstream>

namespace hepatica::io {

void writeTextFile(const std::string& path, const std::string& text, const WriteOptions& options) {
  detail::AtomicWrite write(path, options);
  {
    std::ofstream out(write.tempPath(), std::ios::binary);
    out << text;
    if (!out) throw IOError(path, "could not write");
  }
  write.commit();
}

} // namespace hepatica::io
