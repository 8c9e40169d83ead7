#include "mapping/SerialOpenMP.h"

#include <cstdlib>

#include <dlfcn.h>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hepatica {

namespace {
thread_local int guardDepth = 0;

// The system BLAS is OpenBLAS's pthread build (scripts/install-deps.sh): safe
// to call from several threads at once, unlike its serial build. One BLAS
// thread, as with OpenMP above: CHOLMOD's blocks on meshes are too small to
// share, the machine's cores belong to our own threads, and one thread gives
// the same rounding on every machine. OPENBLAS_NUM_THREADS, when set, wins.
// Runs when the library is loaded, after the BLAS it links.
const bool blasOnOneThread = [] {
  if (std::getenv("OPENBLAS_NUM_THREADS") != nullptr) return false;
  using SetThreads = void (*)(int);
  const auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set == nullptr) return false; // another BLAS: nothing to pin
  set(1);
  return true;
}();
}

bool SerialOpenMP::active() { return guardDepth > 0; }

#ifdef _OPENMP
SerialOpenMP::SerialOpenMP() : active_(std::getenv("OMP_NUM_THREADS") == nullptr) {
  if (!active_) return;
  saved_ = omp_get_max_threads();
  savedLevels_ = omp_get_max_active_levels();
  omp_set_num_threads(1);
  // CHOLMOD's supernodal kernels also open regions with a fixed
  // num_threads(4), which the thread count does not reach; no active level
  // makes them run on the calling thread alone (where GOMP_parallel below
  // forwards to libgomp).
  omp_set_max_active_levels(0);
  ++guardDepth;
}

SerialOpenMP::~SerialOpenMP() {
  if (!active_) return;
  --guardDepth;
  omp_set_num_threads(saved_);
  omp_set_max_active_levels(savedLevels_);
}
#else
SerialOpenMP::SerialOpenMP() = default;
SerialOpenMP::~SerialOpenMP() = default;
#endif

} // namespace hepatica

#ifdef _OPENMP
// Interposes libgomp's entry point for `#pragma omp parallel` (libcholmod
// imports only this one and omp_get_num_threads/omp_get_thread_num). This
// library precedes libgomp in the lookup order of every executable that
// links it, so CHOLMOD's calls land here. Inside a guard at OpenMP level 0
// the body runs as the team of one it would get anyway, minus the team
// set-up and the futex wake: omp_get_thread_num() is 0 and
// omp_get_num_threads() 1 outside a region, and libgomp's work-sharing and
// barriers accept a caller without a team. Everywhere else (no guard, or
// OMP_NUM_THREADS set, or inside a region) libgomp does the work.
extern "C" __attribute__((visibility("default"))) void GOMP_parallel(void (*fn)(void*), void* data,
                                                                     unsigned numThreads, unsigned flags) {
  if (hepatica::SerialOpenMP::active() && omp_get_level() == 0) {
    fn(data);
    return;
  }
  using Parallel = void (*)(void (*)(void*), void*, unsigned, unsigned);
  static const Parallel next = reinterpret_cast<Parallel>(dlsym(RTLD_NEXT, "GOMP_parallel"));
  if (!next) std::abort(); // no libgomp behind us: nothing can run the region
  next(fn, data, numThreads, flags);
}
#endif
