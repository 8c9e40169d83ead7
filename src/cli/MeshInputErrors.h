#pragma once
// How the mapping subcommands (map, register) report what the mapping core
// refuses about their input meshes.
#include <stdexcept>
#include <string>

#include "CliSupport.h"
#include "mapping/MapQuality.h"

namespace hepatica::cli {

/// Runs `fn`; a refused mesh or landmark set, and a map that stays folded,
/// are properties of the input: bad input (exit 2), named by the mesh's path.
template <class Fn>
auto namingMesh(const std::string& path, Fn&& fn) {
  try {
    return fn();
  } catch (const FoldedMapError& e) {
    throw BadInputError(path + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw BadInputError(path + ": " + e.what());
  }
}

} // namespace hepatica::cli
