#pragma once
// CHOLMOD runs OpenMP regions inside every supernode (zeroing, scatter),
// thousands per factorisation; their fork/join and spin-waiting cost more
// than they save on meshes (docs/mapping.md: at 50k, 0.79 s process CPU
// with two threads, 0.49 s serial). Serial for the lifetime of the guard in
// the calling thread, unless the user chose a thread count with
// OMP_NUM_THREADS. Threads of our own need their own guard: the setting is
// per thread.
#include <cstdlib>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace hepatica {

class SerialOpenMP {
public:
#ifdef _OPENMP
  SerialOpenMP() : saved_(omp_get_max_threads()), active_(std::getenv("OMP_NUM_THREADS") == nullptr) {
    if (active_) omp_set_num_threads(1);
  }
  ~SerialOpenMP() {
    if (active_) omp_set_num_threads(saved_);
  }
  SerialOpenMP(const SerialOpenMP&) = delete;
  SerialOpenMP& operator=(const SerialOpenMP&) = delete;

private:
  int saved_;
  bool active_;
#endif
};

} // namespace hepatica
