#pragma once
// Text outputs (JSON, SVG, CSV, HTML reports) written atomically: a reader
// never sees half a file, and a failed write leaves the old file in place.
#include <string>

#include "io/IOCommon.h"

namespace hepatica::io {

/// Writes `text` to `path` through a temporary file renamed into place;
/// throws IOError naming the path when it cannot be written or is a
/// protected input.
void writeTextFile(const std::string& path, const std::string& text, const WriteOptions& options = {});

} // namespace hepatica::io
