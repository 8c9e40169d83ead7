#pragma once
// CHOLMOD runs OpenMP regions inside every supernode (zeroing, scatter),
// thousands per factorisation; their fork/join and spin-waiting cost more
// than they save on meshes (docs/mapping.md: at 50k, 0.79 s process CPU
// with two threads, 0.49 s serial). Serial for the lifetime of the guard in
// the calling thread, unless the user chose a thread count with
// OMP_NUM_THREADS. Threads of our own need their own guard: both settings
// are per thread (libgomp).
#include <cstdlib>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace hepatica {

class SerialOpenMP {
public:
#ifdef _OPENMP
  SerialOpenMP()
      : saved_(omp_get_max_threads()), savedLevels_(omp_get_max_active_levels()),
        active_(std::getenv("OMP_NUM_THREADS") == nullptr) {
    if (!active_) return;
    omp_set_num_threads(1);
    // CHOLMOD's supernodal kernels also open regions with a fixed
    // num_threads(4), which the thread count does not reach; no active
    // level makes them run on the calling thread alone.
    omp_set_max_active_levels(0);
  }
  ~SerialOpenMP() {
    if (!active_) return;
    omp_set_num_threads(saved_);
    omp_set_max_active_levels(savedLevels_);
  }
  SerialOpenMP(const SerialOpenMP&) = delete;
  SerialOpenMP& operator=(const SerialOpenMP&) = delete;

private:
  int saved_, savedLevels_;
  bool active_;
#endif
};

} // namespace hepatica
