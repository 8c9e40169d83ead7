#pragma once
// Moved to mesh/SurfaceLocator.h (closest point on any surface, not only for
// landmarks); this forward stays until the last includes of this path are updated.
#include "mesh/SurfaceLocator.h"
