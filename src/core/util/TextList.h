#pragma once
// Lists typed as text ("1,2,3,4,10", "all; 1,2,3"): the non-empty parts,
// with the blanks around each removed, so "1, 2,,10" is 1, 2, 10.
#include <string>
#include <vector>

namespace hepatica {

std::vector<std::string> splitList(const std::string& text, char separator = ',');

} // namespace hepatica
