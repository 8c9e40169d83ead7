#pragma once
// CHOLMOD runs OpenMP regions inside every supernode (zeroing, scatter),
// thousands per factorisation; their fork/join and spin-waiting cost more
// than they save on meshes (docs/mapping.md: at 50k, 0.79 s process CPU
// with two threads, 0.49 s serial). Serial for the lifetime of the guard in
// the calling thread, unless the user chose a thread count with
// OMP_NUM_THREADS. Threads of our own need their own guard: the settings
// are per thread (libgomp).
//
// Even a team of one costs a futex system call per region in libgomp (its
// end-of-region barrier wakes unconditionally): 50k such calls per 50k
// factorisation. SerialOpenMP.cpp therefore also defines GOMP_parallel,
// which, inside a guard and outside any OpenMP region, runs the region's
// body on the calling thread and otherwise forwards to libgomp.

namespace hepatica {

class SerialOpenMP {
public:
  SerialOpenMP();
  ~SerialOpenMP();
  SerialOpenMP(const SerialOpenMP&) = delete;
  SerialOpenMP& operator=(const SerialOpenMP&) = delete;

  /// True while a guard is active in the calling thread.
  static bool active();

private:
  int saved_ = 1, savedLevels_ = 1;
  bool active_ = false;
};

} // namespace hepatica
