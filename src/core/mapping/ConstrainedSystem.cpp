#include "mapping/ConstrainedSystem.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <mutex>
#include <stdexcept>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <sys/mman.h>

#include "mapping/SerialOpenMP.h"
#include "mapping/TwoWayCholesky.h"

namespace hepatica {

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

const char* toString(SparseBackend backend) {
  switch (backend) {
  case SparseBackend::Auto: return "cholmod-auto";
  case SparseBackend::CholmodSupernodal: return "cholmod-supernodal";
  case SparseBackend::CholmodSimplicial: return "cholmod-simplicial";
  case SparseBackend::EigenLDLT: return "eigen-ldlt";
  case SparseBackend::CholmodTwoThreads: return "cholmod-two-threads";
  }
  return "?";
}

namespace {
using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
/// Large CHOLMOD blocks (factor, supernodal workspace) on 2 MiB-aligned
/// memory with a transparent-huge-page hint: on this kind of virtual machine
/// first-touch faults of 4 KiB pages are a large share of a one-shot
/// factorisation (as in evaluation/DistanceTransform.cpp). The memory is
/// ordinary malloc memory, so free/realloc of blocks from either allocator
/// stay valid (other SuiteSparse users in the process are unaffected).
/// From 2 MiB (was 4): the 10k map's simplicial factor (3.3 MB of values)
/// then gets huge pages too, 66 -> 50 ms; 1 MiB measured no better at 10k
/// and slower at 50k (docs/mapping.md, "Session 4").
constexpr size_t kHugeThreshold = size_t(2) << 20, kHugeAlign = size_t(2) << 20;

void* hugeMalloc(size_t bytes) {
  if (bytes < kHugeThreshold) return std::malloc(bytes);
  const size_t rounded = (bytes + kHugeAlign - 1) / kHugeAlign * kHugeAlign;
  void* p = nullptr;
  if (posix_memalign(&p, kHugeAlign, rounded) != 0) return nullptr;
#ifdef MADV_HUGEPAGE
  madvise(p, rounded, MADV_HUGEPAGE); // a hint; failure just means 4 KiB pages
#endif
  return p;
}

void* hugeCalloc(size_t count, size_t size) {
  if (size != 0 && count > SIZE_MAX / size) return nullptr;
  const size_t bytes = count * size;
  if (bytes < kHugeThreshold) return std::calloc(count, size);
  void* p = hugeMalloc(bytes);
  if (p) std::memset(p, 0, bytes);
  return p;
}

void useHugePagesForCholmod() {
  static std::once_flag once;
  std::call_once(once, [] {
    SuiteSparse_config.malloc_func = hugeMalloc;
    SuiteSparse_config.calloc_func = hugeCalloc;
  });
}

/// Eigen's CHOLMOD wrapper with its factor in reach (a protected member).
class Cholmod : public Eigen::CholmodDecomposition<SpMat, Eigen::Lower> {
public:
  cholmod_factor* factor() { return m_cholmodFactor; }
};

// CholmodTwoThreads factorises one system below this many unknowns: at 10k
// the split measured 15-30 % more CPU than one simplicial factorisation
// (docs/mapping.md, "Session 4").
constexpr int kTwoThreadsFrom = 20000;

// Local (row, col) of the six stored element entries.
constexpr int kRow[6] = {0, 1, 2, 1, 2, 2};
constexpr int kCol[6] = {0, 1, 2, 0, 1, 0};
} // namespace

struct ConstrainedSystem::Impl {
  int n = 0;
  Faces faces;
  std::vector<int> constrained;
  std::vector<int> freeIndex, conIndex; // per vertex, -1 when not of that kind
  int nFree = 0;
  SparseBackend backend;
  SpMat A;                       // lower triangle of the free-free block
  std::vector<int> slot;         // 6 per face: index into A's values, or -1
  std::vector<int> diagonalSlot; // per free vertex
  ElementMatrices elements;      // last factorised values (for the coupling in solve)
  Cholmod cholmod;
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> ldlt;
  TwoWayCholesky twoWay; // CholmodTwoThreads, once its analysis found a split
  bool manyFactorizations = false;
  bool keepAll = false; // KeepAllVertices: constrained vertices are identity rows of A
  bool analysed = false, factorised = false;
  // Factor reuse: `haveFactor` a valid factor of some earlier values,
  // `current` of the values in A now.
  FactorReuse reuse;
  SolveStats stats;
  bool haveFactor = false, current = false, refactorNext = false;
  // A simplicial copy of a supernodal factor for the conjugate-gradient
  // preconditioner: CHOLMOD's supernodal solve with two right-hand sides
  // runs BLAS kernels on tiny blocks, the simplicial one is about twice as
  // fast (docs/mapping.md).
  cholmod_factor* simplicialCopy = nullptr;

  ~Impl() { dropSimplicialCopy(); }

  void dropSimplicialCopy() {
    if (simplicialCopy) cholmod_free_factor(&simplicialCopy, &cholmod.cholmod());
  }

  void makeSimplicialCopy() {
    dropSimplicialCopy();
    cholmod_factor* f = cholmod.factor();
    if (!f || !f->is_super) return;
    simplicialCopy = cholmod_copy_factor(f, &cholmod.cholmod());
    if (simplicialCopy && !cholmod_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, simplicialCopy, &cholmod.cholmod()))
      dropSimplicialCopy();
  }

  Eigen::MatrixXd preconditionerSolve(Eigen::MatrixXd& r) {
    if (!simplicialCopy) return factorSolve(r);
    cholmod_dense view = Eigen::viewAsCholmod(r);
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, simplicialCopy, &view, &cholmod.cholmod());
    if (!x) return factorSolve(r);
    Eigen::MatrixXd out = Eigen::Map<Eigen::MatrixXd>(static_cast<double*>(x->x), r.rows(), r.cols());
    cholmod_free_dense(&x, &cholmod.cholmod());
    return out;
  }

  bool numericFactorization() {
    const SerialOpenMP serial;
    const double start = threadCpuSeconds();
    bool ok;
    if (!analysed && backend == SparseBackend::CholmodTwoThreads &&
        (nFree < kTwoThreadsFrom || !twoWay.analyze(A))) {
      backend = SparseBackend::Auto; // small, or no balanced split: one factorisation
      configureCholmod();
    }
    if (backend == SparseBackend::CholmodTwoThreads) {
      ok = twoWay.factorize(A);
    } else if (backend == SparseBackend::EigenLDLT) {
      if (!analysed) ldlt.analyzePattern(A);
      ldlt.factorize(A);
      ok = ldlt.info() == Eigen::Success;
    } else {
      if (!analysed) cholmod.analyzePattern(A);
      cholmod.factorize(A);
      ok = cholmod.info() == Eigen::Success;
    }
    analysed = true;
    ++stats.factorizations;
    stats.factorSeconds += threadCpuSeconds() - start;
    haveFactor = current = ok;
    refactorNext = false;
    if (reuse.enabled && ok && backend != SparseBackend::EigenLDLT) makeSimplicialCopy();
    return ok;
  }

  Eigen::MatrixXd factorSolve(const Eigen::MatrixXd& b) const {
    const SerialOpenMP serial;
    if (backend == SparseBackend::CholmodTwoThreads) return twoWay.solve(b);
    return backend == SparseBackend::EigenLDLT ? Eigen::MatrixXd(ldlt.solve(b)) : Eigen::MatrixXd(cholmod.solve(b));
  }

  /// Conjugate gradients on A x = b, column by column in lockstep,
  /// preconditioned by the factor of earlier values. False when a column
  /// does not reach the tolerance in time or the iteration breaks down
  /// (A not positive definite).
  bool conjugateGradients(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) {
    const Eigen::Index k = b.cols();
    const auto a = A.selfadjointView<Eigen::Lower>();
    const Eigen::RowVectorXd bNorm = b.colwise().norm();
    x = Eigen::MatrixXd::Zero(b.rows(), k);
    Eigen::MatrixXd r = b, z = preconditionerSolve(r), p = z, q(b.rows(), k);
    Eigen::RowVectorXd rz = (r.array() * z.array()).colwise().sum();
    auto relative = [&](const Eigen::MatrixXd& res, Eigen::Index j) { return bNorm[j] > 0 ? res.col(j).norm() / bNorm[j] : 0.0; };
    std::vector<char> done(size_t(k), 0);
    for (int it = 1; it <= reuse.maxIterations; ++it) {
      ++stats.iterations;
      q.noalias() = a * p;
      bool all = true;
      for (Eigen::Index j = 0; j < k; ++j) {
        if (done[size_t(j)]) continue;
        const double pq = p.col(j).dot(q.col(j));
        if (!(pq > 0.0)) return false;
        const double alpha = rz[j] / pq;
        x.col(j) += alpha * p.col(j);
        r.col(j) -= alpha * q.col(j);
        all = all && relative(r, j) <= reuse.tolerance;
      }
      if (all) {
        // The recurrence drifts from the true residual: check that one.
        const Eigen::MatrixXd trueResidual = b - a * x;
        double worst = 0.0;
        for (Eigen::Index j = 0; j < k; ++j) worst = std::max(worst, relative(trueResidual, j));
        if (worst <= reuse.tolerance) {
          stats.maxRelativeResidual = std::max(stats.maxRelativeResidual, worst);
          refactorNext = it > reuse.refactorAfter;
          return true;
        }
        r = trueResidual; // restart from the true residual
        std::fill(done.begin(), done.end(), 0);
        z = preconditionerSolve(r);
        p = z;
        rz = (r.array() * z.array()).colwise().sum();
        continue;
      }
      z = preconditionerSolve(r);
      for (Eigen::Index j = 0; j < k; ++j) {
        if (done[size_t(j)]) continue;
        if (relative(r, j) <= reuse.tolerance) {
          done[size_t(j)] = 1;
          continue;
        }
        const double rzNew = r.col(j).dot(z.col(j));
        p.col(j) = z.col(j) + (rzNew / rz[j]) * p.col(j);
        rz[j] = rzNew;
      }
    }
    return false;
  }

  /// The free unknowns for `b`: with a factor of the current values
  /// directly, else by conjugate gradients and, failing those, a fresh
  /// factorisation (NaN when that fails: the matrix is not positive definite).
  Eigen::MatrixXd freeSolution(const Eigen::MatrixXd& b) {
    const double start = threadCpuSeconds(), factorBefore = stats.factorSeconds;
    Eigen::MatrixXd x = freeSolutionUntimed(b);
    stats.solveSeconds += threadCpuSeconds() - start - (stats.factorSeconds - factorBefore);
    return x;
  }

  Eigen::MatrixXd freeSolutionUntimed(const Eigen::MatrixXd& b) {
    if (!current && haveFactor) {
      Eigen::MatrixXd x;
      const SerialOpenMP serial;
      if (conjugateGradients(b, x)) {
        ++stats.iterativeSolves;
        return x;
      }
    }
    if (!current && !numericFactorization())
      return Eigen::MatrixXd::Constant(b.rows(), b.cols(), std::numeric_limits<double>::quiet_NaN());
    ++stats.directSolves;
    return factorSolve(b);
  }

  int findSlot(int row, int col) const {
    if (row < col) std::swap(row, col);
    const int* begin = A.innerIndexPtr() + A.outerIndexPtr()[col];
    const int* end = A.innerIndexPtr() + A.outerIndexPtr()[col + 1];
    const int* it = std::lower_bound(begin, end, row);
    return int(it - A.innerIndexPtr());
  }

  /// Lower-triangle CSC pattern straight from the faces: per column the
  /// diagonal and the free neighbours below it, counted, filled, then sorted
  /// and de-duplicated in place (a vertex has few neighbours), without a
  /// triplet list or a sorting pass over the whole matrix.
  void buildPattern() {
    std::vector<int> count(size_t(nFree) + 1, 1); // the diagonal
    for (Eigen::Index f = 0; f < faces.rows(); ++f)
      for (int e = 3; e < 6; ++e) {
        const int r = freeIndex[faces(f, kRow[e])], c = freeIndex[faces(f, kCol[e])];
        if (r >= 0 && c >= 0) ++count[size_t(std::min(r, c))];
      }
    std::vector<int> start(size_t(nFree) + 1, 0);
    for (int c = 0; c < nFree; ++c) start[size_t(c) + 1] = start[size_t(c)] + count[size_t(c)];
    std::vector<int> rows(size_t(start[size_t(nFree)])), fill(start.begin(), start.end() - 1);
    for (int c = 0; c < nFree; ++c) rows[size_t(fill[size_t(c)]++)] = c;
    for (Eigen::Index f = 0; f < faces.rows(); ++f)
      for (int e = 3; e < 6; ++e) {
        const int r = freeIndex[faces(f, kRow[e])], c = freeIndex[faces(f, kCol[e])];
        if (r >= 0 && c >= 0) rows[size_t(fill[size_t(std::min(r, c))]++)] = std::max(r, c);
      }
    // Each interior edge came once per adjacent face: sort and compact each column.
    std::vector<int> outer(size_t(nFree) + 1, 0);
    int nnz = 0;
    for (int c = 0; c < nFree; ++c) {
      int* begin = rows.data() + start[size_t(c)];
      int* end = rows.data() + start[size_t(c) + 1];
      std::sort(begin, end);
      end = std::unique(begin, end);
      outer[size_t(c)] = nnz;
      for (const int* it = begin; it != end; ++it) rows[size_t(nnz++)] = *it;
    }
    outer[size_t(nFree)] = nnz;
    A.resize(nFree, nFree);
    A.resizeNonZeros(nnz);
    std::copy(outer.begin(), outer.end(), A.outerIndexPtr());
    std::copy(rows.begin(), rows.begin() + nnz, A.innerIndexPtr());
    std::fill(A.valuePtr(), A.valuePtr() + nnz, 0.0);
    slot.assign(size_t(faces.rows()) * 6, -1);
    for (Eigen::Index f = 0; f < faces.rows(); ++f)
      for (int e = 0; e < 6; ++e) {
        const int r = freeIndex[faces(f, kRow[e])], c = freeIndex[faces(f, kCol[e])];
        if (r >= 0 && c >= 0) slot[size_t(f) * 6 + e] = findSlot(r, c);
      }
    diagonalSlot.resize(size_t(nFree));
    for (int i = 0; i < nFree; ++i) diagonalSlot[size_t(i)] = outer[size_t(i)]; // the smallest row of column i
  }

  void setConstrained(std::vector<int> list);

  void configureCholmod() {
    // Auto: measured on these meshes (docs/mapping.md, "Session 5"): since
    // CHOLMOD's OpenMP regions run inline (SerialOpenMP.cpp), supernodal
    // LL^T (BLAS-3) wins from ~2k unknowns (10k: 31 vs 46 ms per map),
    // simplicial LDL^T below. Systems refactorised many times (FLASH's, with
    // factor reuse and a simplicial copy for the preconditioner) keep the
    // earlier 30k switch, not re-measured.
    const int supernodalAbove = manyFactorizations || reuse.enabled ? 30000 : 2000;
    const bool supernodal = backend == SparseBackend::CholmodSupernodal ||
                            (backend == SparseBackend::Auto && nFree > supernodalAbove);
    cholmod.setMode(supernodal ? Eigen::CholmodSupernodalLLt : Eigen::CholmodLDLt);
    // AMD only: CHOLMOD's default also tries METIS when AMD fills much, which
    // costs more in analysis than it saves on these planar-like graphs.
    cholmod.cholmod().nmethods = 1;
    cholmod.cholmod().method[0].ordering = manyFactorizations && nFree > 20000 ? CHOLMOD_METIS : CHOLMOD_AMD;
    cholmod.cholmod().postorder = 1;
  }
};

void ConstrainedSystem::Impl::setConstrained(std::vector<int> list) {
  std::sort(list.begin(), list.end());
  list.erase(std::unique(list.begin(), list.end()), list.end());
  for (const int v : list)
    if (v < 0 || v >= n) throw std::invalid_argument("constrained vertex index out of range");
  constrained = std::move(list);
  conIndex.assign(size_t(n), -1);
  for (size_t i = 0; i < constrained.size(); ++i) conIndex[size_t(constrained[i])] = int(i);
  // Without keepAll the constrained vertices leave the system.
  freeIndex.assign(size_t(n), 0);
  nFree = 0;
  for (int v = 0; v < n; ++v) freeIndex[size_t(v)] = keepAll || conIndex[size_t(v)] < 0 ? nFree++ : -1;
}

ConstrainedSystem::ConstrainedSystem(int vertexCount, const Faces& faces, std::vector<int> constrained,
                                     SparseBackend backend, bool manyFactorizations)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.n = vertexCount;
  m.faces = faces;
  m.backend = backend;
  m.setConstrained(std::move(constrained));
  m.manyFactorizations = manyFactorizations;
  if (backend != SparseBackend::EigenLDLT) useHugePagesForCholmod();
  m.buildPattern();
  if (backend != SparseBackend::EigenLDLT && backend != SparseBackend::CholmodTwoThreads) m.configureCholmod();
}

ConstrainedSystem::ConstrainedSystem(int vertexCount, const Faces& faces, std::vector<int> constrained,
                                     KeepAllVertices, SparseBackend backend)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.n = vertexCount;
  m.faces = faces;
  m.backend = backend;
  m.keepAll = true;
  m.setConstrained(std::move(constrained));
  if (backend != SparseBackend::EigenLDLT) useHugePagesForCholmod();
  m.buildPattern();
  if (backend != SparseBackend::EigenLDLT && backend != SparseBackend::CholmodTwoThreads) m.configureCholmod();
}

void ConstrainedSystem::setConstrained(std::vector<int> constrained) {
  Impl& m = *impl_;
  if (!m.keepAll) throw std::logic_error("ConstrainedSystem::setConstrained needs a KeepAllVertices system");
  m.setConstrained(std::move(constrained));
  m.factorised = m.current = m.haveFactor = false;
}

ConstrainedSystem::~ConstrainedSystem() = default;

bool ConstrainedSystem::factorize(const ElementMatrices& elements, const Eigen::VectorXd& diagonal) {
  Impl& m = *impl_;
  if (elements.rows() != m.faces.rows()) throw std::invalid_argument("one element matrix per face expected");
  m.elements = elements;
  double* values = m.A.valuePtr();
  std::fill(values, values + m.A.nonZeros(), 0.0);
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f)
    for (int e = 0; e < 6; ++e) {
      const int s = m.slot[size_t(f) * 6 + e];
      if (s >= 0 && (!m.keepAll || (m.conIndex[m.faces(f, kRow[e])] < 0 && m.conIndex[m.faces(f, kCol[e])] < 0)))
        values[s] += elements(f, e);
    }
  if (diagonal.size() == m.n)
    for (int v = 0; v < m.n; ++v)
      if (m.conIndex[v] < 0) values[m.diagonalSlot[m.freeIndex[v]]] += diagonal[v];
  if (m.keepAll)
    for (const int v : m.constrained) values[m.diagonalSlot[m.freeIndex[v]]] = 1.0;
  m.current = false;
  if (m.nFree == 0) return m.factorised = true;
  // Reuse: the factor of earlier values preconditions the solves; whether
  // these values are positive definite shows in solve().
  if (m.reuse.enabled && m.haveFactor && !m.refactorNext) return m.factorised = true;
  return m.factorised = m.numericFactorization();
}

Eigen::MatrixXd ConstrainedSystem::solve(const Eigen::MatrixXd& constrainedValues, const Eigen::MatrixXd& rhs) const {
  const Impl& m = *impl_; // freeSolution() may refactorise (factor reuse)
  if (!m.factorised) throw std::logic_error("ConstrainedSystem::solve before a successful factorize");
  const Eigen::Index k = constrainedValues.cols();
  if (constrainedValues.rows() != Eigen::Index(m.constrained.size()))
    throw std::invalid_argument("one value row per constrained vertex expected");
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(m.nFree, k);
  if (rhs.size() > 0)
    for (int v = 0; v < m.n; ++v)
      if (m.conIndex[v] < 0) b.row(m.freeIndex[v]) = rhs.row(v);
  if (m.keepAll) // identity rows
    for (size_t i = 0; i < m.constrained.size(); ++i) b.row(m.freeIndex[m.constrained[i]]) = constrainedValues.row(Eigen::Index(i));
  // Move the known values to the right-hand side: b_f -= A_fc x_c.
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f)
    for (int e = 3; e < 6; ++e) {
      const int vr = m.faces(f, kRow[e]), vc = m.faces(f, kCol[e]);
      const double a = m.elements(f, e);
      if (m.conIndex[vr] < 0 && m.conIndex[vc] >= 0) b.row(m.freeIndex[vr]) -= a * constrainedValues.row(m.conIndex[vc]);
      else if (m.conIndex[vc] < 0 && m.conIndex[vr] >= 0)
        b.row(m.freeIndex[vc]) -= a * constrainedValues.row(m.conIndex[vr]);
    }
  Eigen::MatrixXd xf;
  if (m.nFree > 0) xf = impl_->freeSolution(b);
  Eigen::MatrixXd x(m.n, k);
  for (int v = 0; v < m.n; ++v)
    x.row(v) = m.conIndex[v] < 0 ? Eigen::MatrixXd(xf.row(m.freeIndex[v])) : Eigen::MatrixXd(constrainedValues.row(m.conIndex[v]));
  return x;
}

void ConstrainedSystem::setFactorReuse(const FactorReuse& reuse) {
  Impl& m = *impl_;
  m.reuse = reuse;
  // The supernodal switch depends on it (configureCholmod).
  if (!m.analysed && m.backend != SparseBackend::EigenLDLT && m.backend != SparseBackend::CholmodTwoThreads)
    m.configureCholmod();
}
const SolveStats& ConstrainedSystem::stats() const { return impl_->stats; }
const std::vector<int>& ConstrainedSystem::constrained() const { return impl_->constrained; }
int ConstrainedSystem::freeCount() const { return impl_->n - int(impl_->constrained.size()); }
SparseBackend ConstrainedSystem::backend() const { return impl_->backend; }

} // namespace hepatica
