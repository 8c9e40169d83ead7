#include "mapping/ConstrainedSystem.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <sys/mman.h>

namespace hepatica {

const char* toString(SparseBackend backend) {
  switch (backend) {
  case SparseBackend::Auto: return "cholmod-auto";
  case SparseBackend::CholmodSupernodal: return "cholmod-supernodal";
  case SparseBackend::CholmodSimplicial: return "cholmod-simplicial";
  case SparseBackend::EigenLDLT: return "eigen-ldlt";
  }
  return "?";
}

namespace {
using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
/// CHOLMOD runs OpenMP regions inside every supernode (zeroing, scatter),
/// thousands per factorisation; their fork/join and spin-waiting cost more
/// than they save on meshes (docs/mapping.md: at 50k, 0.79 s process CPU
/// with two threads, 0.49 s serial). Serial for the duration of a call,
/// unless the user chose a thread count with OMP_NUM_THREADS.
class SerialOpenMP {
public:
#ifdef _OPENMP
  SerialOpenMP() : saved_(omp_get_max_threads()), active_(std::getenv("OMP_NUM_THREADS") == nullptr) {
    if (active_) omp_set_num_threads(1);
  }
  ~SerialOpenMP() {
    if (active_) omp_set_num_threads(saved_);
  }

private:
  int saved_;
  bool active_;
#endif
};

/// Large CHOLMOD blocks (factor, supernodal workspace) on 2 MiB-aligned
/// memory with a transparent-huge-page hint: on this kind of virtual machine
/// first-touch faults of 4 KiB pages are a large share of a one-shot
/// factorisation (as in evaluation/DistanceTransform.cpp). The memory is
/// ordinary malloc memory, so free/realloc of blocks from either allocator
/// stay valid (other SuiteSparse users in the process are unaffected).
constexpr size_t kHugeThreshold = size_t(4) << 20, kHugeAlign = size_t(2) << 20;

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
  Eigen::CholmodDecomposition<SpMat, Eigen::Lower> cholmod;
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> ldlt;
  bool analysed = false, factorised = false;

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

  void configureCholmod(bool manyFactorizations) {
    // Auto: measured on these meshes (docs/mapping.md), simplicial LDL^T wins
    // below ~30k unknowns, supernodal LL^T (BLAS-3) above (2x at 200k).
    const bool supernodal = backend == SparseBackend::CholmodSupernodal || (backend == SparseBackend::Auto && nFree > 30000);
    cholmod.setMode(supernodal ? Eigen::CholmodSupernodalLLt : Eigen::CholmodLDLt);
    // AMD only: CHOLMOD's default also tries METIS when AMD fills much, which
    // costs more in analysis than it saves on these planar-like graphs.
    cholmod.cholmod().nmethods = 1;
    cholmod.cholmod().method[0].ordering = manyFactorizations && nFree > 20000 ? CHOLMOD_METIS : CHOLMOD_AMD;
    cholmod.cholmod().postorder = 1;
  }
};

ConstrainedSystem::ConstrainedSystem(int vertexCount, const Faces& faces, std::vector<int> constrained,
                                     SparseBackend backend, bool manyFactorizations)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.n = vertexCount;
  m.faces = faces;
  m.backend = backend;
  std::sort(constrained.begin(), constrained.end());
  constrained.erase(std::unique(constrained.begin(), constrained.end()), constrained.end());
  m.constrained = std::move(constrained);
  m.freeIndex.assign(size_t(vertexCount), 0);
  m.conIndex.assign(size_t(vertexCount), -1);
  for (size_t i = 0; i < m.constrained.size(); ++i) {
    const int v = m.constrained[i];
    if (v < 0 || v >= vertexCount) throw std::invalid_argument("constrained vertex index out of range");
    m.conIndex[v] = int(i);
    m.freeIndex[v] = -1;
  }
  for (int v = 0; v < vertexCount; ++v)
    if (m.freeIndex[v] >= 0) m.freeIndex[v] = m.nFree++;
  if (backend != SparseBackend::EigenLDLT) useHugePagesForCholmod();
  m.buildPattern();
  if (backend != SparseBackend::EigenLDLT) m.configureCholmod(manyFactorizations);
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
      if (s >= 0) values[s] += elements(f, e);
    }
  if (diagonal.size() == m.n)
    for (int v = 0; v < m.n; ++v)
      if (m.freeIndex[v] >= 0) values[m.diagonalSlot[m.freeIndex[v]]] += diagonal[v];
  m.factorised = false;
  if (m.nFree == 0) return m.factorised = true;
  const SerialOpenMP serial;
  if (m.backend == SparseBackend::EigenLDLT) {
    if (!m.analysed) m.ldlt.analyzePattern(m.A);
    m.ldlt.factorize(m.A);
    m.factorised = m.ldlt.info() == Eigen::Success;
  } else {
    if (!m.analysed) m.cholmod.analyzePattern(m.A);
    m.cholmod.factorize(m.A);
    m.factorised = m.cholmod.info() == Eigen::Success;
  }
  m.analysed = true;
  return m.factorised;
}

Eigen::MatrixXd ConstrainedSystem::solve(const Eigen::MatrixXd& constrainedValues, const Eigen::MatrixXd& rhs) const {
  const Impl& m = *impl_;
  if (!m.factorised) throw std::logic_error("ConstrainedSystem::solve before a successful factorize");
  const Eigen::Index k = constrainedValues.cols();
  if (constrainedValues.rows() != Eigen::Index(m.constrained.size()))
    throw std::invalid_argument("one value row per constrained vertex expected");
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(m.nFree, k);
  if (rhs.size() > 0)
    for (int v = 0; v < m.n; ++v)
      if (m.freeIndex[v] >= 0) b.row(m.freeIndex[v]) = rhs.row(v);
  // Move the known values to the right-hand side: b_f -= A_fc x_c.
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f)
    for (int e = 3; e < 6; ++e) {
      const int vr = m.faces(f, kRow[e]), vc = m.faces(f, kCol[e]);
      const double a = m.elements(f, e);
      if (m.freeIndex[vr] >= 0 && m.conIndex[vc] >= 0) b.row(m.freeIndex[vr]) -= a * constrainedValues.row(m.conIndex[vc]);
      else if (m.freeIndex[vc] >= 0 && m.conIndex[vr] >= 0)
        b.row(m.freeIndex[vc]) -= a * constrainedValues.row(m.conIndex[vr]);
    }
  Eigen::MatrixXd xf;
  const SerialOpenMP serial;
  if (m.nFree > 0) xf = m.backend == SparseBackend::EigenLDLT ? Eigen::MatrixXd(m.ldlt.solve(b)) : Eigen::MatrixXd(m.cholmod.solve(b));
  Eigen::MatrixXd x(m.n, k);
  for (int v = 0; v < m.n; ++v)
    x.row(v) = m.freeIndex[v] >= 0 ? Eigen::MatrixXd(xf.row(m.freeIndex[v])) : Eigen::MatrixXd(constrainedValues.row(m.conIndex[v]));
  return x;
}

const std::vector<int>& ConstrainedSystem::constrained() const { return impl_->constrained; }
int ConstrainedSystem::freeCount() const { return impl_->nFree; }
SparseBackend ConstrainedSystem::backend() const { return impl_->backend; }

} // namespace hepatica
