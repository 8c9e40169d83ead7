#pragma once
// Parsing of comma-separated option values ("512,512,300").
#include <array>
#include <sstream>
#include <string>
#include <vector>

#include "CliSupport.h"
#include "util/TextList.h"

namespace hepatica::cli {

template <class T> std::array<T, 3> parseTriple(const std::string& text, const std::string& option) {
  std::array<T, 3> out{};
  std::stringstream in(text);
  std::string part;
  for (int i = 0; i < 3; ++i) {
    if (!std::getline(in, part, ',')) throw BadInputError(option + " needs three comma-separated values, got '" + text + "'");
    std::stringstream value(part);
    if (!(value >> out[i]) || !value.eof())
      throw BadInputError(option + ": '" + part + "' is not a number (in '" + text + "')");
  }
  if (std::getline(in, part, ',')) throw BadInputError(option + " needs exactly three values, got '" + text + "'");
  return out;
}

/// Non-empty parts of a comma-separated list ("1, 2,,10" -> 1, 2, 10).
inline std::vector<std::string> splitCommaList(const std::string& text) { return splitList(text, ','); }

} // namespace hepatica::cli
