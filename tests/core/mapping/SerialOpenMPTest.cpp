// SerialOpenMP: inside the guard an OpenMP region runs its body once, on the
// calling thread, with work-sharing covering every iteration; outside it (and
// after it) regions get their teams again. The speed of CHOLMOD's supernodal
// factorisation depends on this library's GOMP_parallel being the one the
// process calls, which the last test checks.
#include <cstdlib>
#include <thread>

#include <gtest/gtest.h>

#include "mapping/SerialOpenMP.h"

#include <dlfcn.h>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace hepatica;

namespace {

#ifdef _OPENMP
struct Region {
  int bodies = 0, teamSize = 0;
  bool onCaller = true;
  long sum = 0;
};

// A region of three threads with a statically scheduled loop over 0..999.
Region runRegion() {
  Region r;
  const std::thread::id caller = std::this_thread::get_id();
#pragma omp parallel num_threads(3)
  {
#pragma omp critical
    {
      ++r.bodies;
      r.teamSize = omp_get_num_threads();
      r.onCaller = r.onCaller && std::this_thread::get_id() == caller;
    }
    long partial = 0;
#pragma omp for schedule(static)
    for (int i = 0; i < 1000; ++i) partial += i;
#pragma omp atomic
    r.sum += partial;
  }
  return r;
}
#endif

void skipWithoutGuard() {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP";
#endif
  if (std::getenv("OMP_NUM_THREADS")) GTEST_SKIP() << "OMP_NUM_THREADS is set, which turns the guard off";
}

} // namespace

TEST(SerialOpenMPTest, RegionsRunOnTheCallingThreadInsideTheGuardOnly) {
  skipWithoutGuard();
  if (IsSkipped()) return;
#ifdef _OPENMP
  omp_set_dynamic(0);
  const Region before = runRegion();
  EXPECT_EQ(before.bodies, 3);
  EXPECT_EQ(before.sum, 999 * 1000 / 2);
  {
    const SerialOpenMP outer;
    EXPECT_TRUE(SerialOpenMP::active());
    {
      const SerialOpenMP inner;
      const Region nested = runRegion();
      EXPECT_EQ(nested.bodies, 1);
    }
    EXPECT_TRUE(SerialOpenMP::active()) << "the outer guard is still alive";
    const Region inside = runRegion();
    EXPECT_EQ(inside.bodies, 1);
    EXPECT_EQ(inside.teamSize, 1);
    EXPECT_TRUE(inside.onCaller);
    EXPECT_EQ(inside.sum, 999 * 1000 / 2) << "the loop must cover every iteration";
  }
  EXPECT_FALSE(SerialOpenMP::active());
  const Region after = runRegion();
  EXPECT_EQ(after.bodies, 3);
  EXPECT_EQ(after.sum, 999 * 1000 / 2);
#endif
}

TEST(SerialOpenMPTest, GuardIsPerThread) {
  skipWithoutGuard();
  if (IsSkipped()) return;
  const SerialOpenMP guard;
  bool otherActive = true;
  std::thread([&] { otherActive = SerialOpenMP::active(); }).join();
  EXPECT_TRUE(SerialOpenMP::active());
  EXPECT_FALSE(otherActive);
}

TEST(SerialOpenMPTest, ProcessCallsThisLibrarysParallelEntryPoint) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP";
#else
  void* entry = dlsym(RTLD_DEFAULT, "GOMP_parallel");
  ASSERT_NE(entry, nullptr);
  Dl_info info{};
  ASSERT_NE(dladdr(entry, &info), 0);
  EXPECT_NE(std::string(info.dli_fname).find("hepatica-core"), std::string::npos)
      << "GOMP_parallel resolves to " << info.dli_fname << ", so CHOLMOD's regions pay libgomp's team set-up";
#endif
}

// An OpenBLAS behind CHOLMOD runs on one thread once the library is loaded
// (its pthread build is the system BLAS; two threads would compete with ours
// and change the rounding from machine to machine).
TEST(SerialOpenMPTest, OpenBlasRunsOnOneThread) {
  using GetThreads = int (*)();
  const auto get = reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  if (get == nullptr) GTEST_SKIP() << "the BLAS is not OpenBLAS";
  if (std::getenv("OPENBLAS_NUM_THREADS") != nullptr) GTEST_SKIP() << "OPENBLAS_NUM_THREADS is set";
  EXPECT_EQ(get(), 1);
}
