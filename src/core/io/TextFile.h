#pragma once
// Text outputs (JSON, SVG, CSV, HTML reports) and encoded images written atomically: a reader
// never sees half a file, and a failed write leaves the old file in place.
#include <cstddef>
#include <string>

#include "io/IOCommon.h"

namespace hepatica::io {

/// Writes `text` to `path` through a temporary file renamed into place;
/// throws IOError naming the path when it cannot be written or is a
/// protected input.
void writeTextFile(const std::string& path, const std::string& text, const WriteOptions& options = {});

/// The same for encoded binary outputs (PNG figures).
void writeBinaryFile(const std::string& path, const void* data, std::size_t size, const WriteOptions& options = {});

} // namespace hepatica::io
