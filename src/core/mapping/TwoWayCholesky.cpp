#include "mapping/TwoWayCholesky.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include <cholmod.h>
#include <dlfcn.h>

#include "mapping/MeshAdjacency.h"
#include "mapping/SerialOpenMP.h"

namespace hepatica {

bool blasAllowsConcurrentCalls() {
  // OpenBLAS's serial build (openblas_get_parallel() == 0, libopenblas0-serial)
  // keeps its work buffers unlocked: two factorisations at once corrupted
  // each other's results (TwoWayCholeskyTest, residuals of order 1 in one run
  // of four). Its pthread build, the system BLAS (scripts/install-deps.sh),
  // and ATLAS lock them.
  static const bool allowed = [] {
    using Parallel = int (*)();
    const auto parallel = reinterpret_cast<Parallel>(dlsym(RTLD_DEFAULT, "openblas_get_parallel"));
    return parallel == nullptr || parallel() != 0;
  }();
  return allowed;
}

void inParallel(const std::function<void()>& a, const std::function<void()>& b) {
  if (!blasAllowsConcurrentCalls()) {
    // One after the other: the same arithmetic per half, so the same result.
    a();
    b();
    return;
  }
  std::exception_ptr errorB;
  std::thread worker([&] {
    try {
      b();
    } catch (...) {
      errorB = std::current_exception();
    }
  });
  std::exception_ptr errorA;
  try {
    a();
  } catch (...) {
    errorA = std::current_exception();
  }
  worker.join();
  if (errorA) std::rethrow_exception(errorA);
  if (errorB) std::rethrow_exception(errorB);
}

namespace {

constexpr int kSeparator = 2; // part label of the separator (halves are 0 and 1)
// Simplicial LDL^T below this many unknowns per half, supernodal LL^T
// above: at 25k unknowns (the halves of the 50k map) supernodal measured
// ~20 % less CPU, at 5k simplicial (as for whole systems below 30k).
constexpr int kSupernodalAbove = 15000;

// The symmetric pattern without the diagonal.
CompressedRows graphOf(const TwoWayCholesky::SpMat& lower) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(size_t(lower.nonZeros()));
  for (int c = 0; c < int(lower.cols()); ++c)
    for (TwoWayCholesky::SpMat::InnerIterator it(lower, c); it; ++it)
      if (it.row() != c) edges.emplace_back(c, int(it.row()));
  return symmetricRows(int(lower.cols()), edges);
}

// Breadth-first levels from `source` (-1: not reached); returns the last vertex reached.
int levelsFrom(const CompressedRows& g, int source, std::vector<int>& level) {
  Rings rings = ringsFrom(g, {source});
  level = std::move(rings.level);
  return rings.order.size() == level.size() ? rings.order.back() : -1;
}

// Part of each unknown (0, 1 or kSeparator), or empty when there is no
// balanced split: levels from a far vertex (two sweeps) are rings on a
// mesh; the ring holding the median separates the levels below from those
// above, and its vertices with no neighbour above move below.
std::vector<int> splitByLevels(const CompressedRows& g) {
  const int n = g.rows();
  std::vector<int> level;
  const int far = levelsFrom(g, 0, level);
  if (far < 0 || levelsFrom(g, far, level) < 0) return {}; // not connected
  const int depth = *std::max_element(level.begin(), level.end()) + 1;
  std::vector<int> count(size_t(depth), 0);
  for (int l : level) ++count[size_t(l)];
  int best = -1, below = 0;
  long bestImbalance = n;
  for (int k = 0; k < depth; ++k) {
    const long imbalance = std::labs(long(below) - long(n - below - count[size_t(k)]));
    if (imbalance < bestImbalance) bestImbalance = imbalance, best = k;
    below += count[size_t(k)];
  }
  std::vector<int> part(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) part[size_t(v)] = level[size_t(v)] < best ? 0 : level[size_t(v)] > best ? 1 : kSeparator;
  for (int v = 0; v < n; ++v) {
    if (part[size_t(v)] != kSeparator) continue;
    bool touchesAbove = false;
    for (int e = g.begin(v); e < g.end(v) && !touchesAbove; ++e) touchesAbove = level[size_t(g.at(e))] > best;
    if (!touchesAbove) part[size_t(v)] = 0;
  }
  int sizes[3] = {0, 0, 0};
  for (int p : part) ++sizes[p];
  // A thin, balanced cut or none: a fat separator makes the dense part dominate.
  if (std::min(sizes[0], sizes[1]) < n / 5 || sizes[kSeparator] == 0 || sizes[kSeparator] > n / 10) return {};
  return part;
}

cholmod_dense denseView(Eigen::MatrixXd& m) {
  cholmod_dense d{};
  d.nrow = size_t(m.rows());
  d.ncol = size_t(m.cols());
  d.nzmax = d.nrow * d.ncol;
  d.d = d.nrow;
  d.x = m.data();
  d.xtype = CHOLMOD_REAL;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

} // namespace

struct TwoWayCholesky::Impl {
  // One half with the separator: local unknowns are the half's own in
  // elimination order, then the separator's.
  struct Half {
    cholmod_common c{};
    std::vector<int> own;       // global index of each local own unknown
    std::vector<int> valueFrom; // per entry of K: index into the global matrix's values
    cholmod_sparse* K = nullptr;
    cholmod_factor* L = nullptr;
    Eigen::MatrixXd trailing;   // L_S: the separator's block of the factor (unit lower for LDL^T)
    Eigen::VectorXd trailingD;  // its D (ones for LL^T)
    Eigen::VectorXd ownD;       // D of the own block (empty for LL^T)
    Eigen::MatrixXd schurPart;  // L_S D_S L_S^T = A_SS - A_SH A_HH^-1 A_HS

    Half() { cholmod_start(&c); }
    ~Half() {
      if (L) cholmod_free_factor(&L, &c);
      if (K) cholmod_free_sparse(&K, &c);
      cholmod_finish(&c);
    }
    int ownCount() const { return int(own.size()); }
  };

  int n = 0;
  std::vector<int> part, separator, separatorIndex; // separatorIndex: per unknown, -1 off the separator
  Half half[2];
  struct SeparatorEntry {
    int value, row, col;
  };
  std::vector<SeparatorEntry> separatorEntries; // A_SS in the global values
  Eigen::LLT<Eigen::MatrixXd> schur;
  bool ready = false;

  int separatorCount() const { return int(separator.size()); }

  // Lower CSC of the entries of `lower` whose row and column both have a
  // local index (local[v] >= 0), in local numbering: per column counted,
  // filled, then sorted by row (a column holds a handful of entries).
  // `from` gets each entry's index in `lower`'s values.
  cholmod_sparse* localMatrix(const SpMat& lower, const std::vector<int>& local, int size, int xtype,
                              std::vector<int>* from, cholmod_common& c) const {
    const int* outer = lower.outerIndexPtr();
    const int* inner = lower.innerIndexPtr();
    std::vector<int> start(size_t(size) + 1, 0);
    for (int col = 0; col < n; ++col) {
      const int lc = local[size_t(col)];
      if (lc < 0) continue;
      for (int p = outer[col]; p < outer[col + 1]; ++p) {
        const int lr = local[size_t(inner[p])];
        if (lr >= 0) ++start[size_t(std::min(lr, lc)) + 1];
      }
    }
    for (int j = 0; j < size; ++j) start[size_t(j) + 1] += start[size_t(j)];
    const size_t nnz = size_t(start[size_t(size)]);
    std::vector<std::pair<int, int>> entries(nnz); // (local row, index in lower)
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int col = 0; col < n; ++col) {
      const int lc = local[size_t(col)];
      if (lc < 0) continue;
      for (int p = outer[col]; p < outer[col + 1]; ++p) {
        const int lr = local[size_t(inner[p])];
        if (lr >= 0) entries[size_t(fill[size_t(std::min(lr, lc))]++)] = {std::max(lr, lc), p};
      }
    }
    cholmod_sparse* K = cholmod_allocate_sparse(size_t(size), size_t(size), nnz, 1, 1, -1, xtype, &c);
    if (!K) throw std::bad_alloc();
    std::copy(start.begin(), start.end(), static_cast<int*>(K->p));
    int* Ki = static_cast<int*>(K->i);
    if (from) from->resize(nnz);
    for (int j = 0; j < size; ++j) {
      std::sort(entries.begin() + start[size_t(j)], entries.begin() + start[size_t(j) + 1]);
      for (int e = start[size_t(j)]; e < start[size_t(j) + 1]; ++e) {
        Ki[e] = entries[size_t(e)].first;
        if (from) (*from)[size_t(e)] = entries[size_t(e)].second;
      }
    }
    return K;
  }

  // AMD of the half's own block alone (AMD's order is postordered).
  std::vector<int> ownOrder(const SpMat& lower, int h) {
    std::vector<int> local(size_t(n), -1), members;
    for (int v = 0; v < n; ++v)
      if (part[size_t(v)] == h) local[size_t(v)] = int(members.size()), members.push_back(v);
    const int m = int(members.size());
    Half& H = half[h];
    cholmod_sparse* B = localMatrix(lower, local, m, CHOLMOD_PATTERN, nullptr, H.c);
    std::vector<int> perm(static_cast<size_t>(m));
    const int ok = cholmod_amd(B, nullptr, 0, perm.data(), &H.c);
    cholmod_free_sparse(&B, &H.c);
    if (!ok) throw std::bad_alloc();
    for (int& p : perm) p = members[size_t(p)];
    return perm;
  }

  // K of half h in its local order and its symbolic factorisation (natural
  // order: the separator must stay last).
  bool analyzeHalf(const SpMat& lower, int h) {
    const SerialOpenMP serial;
    Half& H = half[h];
    if (H.L) cholmod_free_factor(&H.L, &H.c); // analysed before
    if (H.K) cholmod_free_sparse(&H.K, &H.c);
    H.own = ownOrder(lower, h);
    const int m = H.ownCount(), size = m + separatorCount();
    std::vector<int> local(size_t(n), -1);
    for (int i = 0; i < m; ++i) local[size_t(H.own[size_t(i)])] = i;
    for (int s = 0; s < separatorCount(); ++s) local[size_t(separator[size_t(s)])] = m + s;
    H.K = localMatrix(lower, local, size, CHOLMOD_REAL, &H.valueFrom, H.c);
    H.c.nmethods = 1;
    H.c.method[0].ordering = CHOLMOD_NATURAL;
    H.c.postorder = 0;
    H.c.supernodal = size > kSupernodalAbove ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    H.L = cholmod_analyze(H.K, &H.c);
    if (!H.L) throw std::bad_alloc();
    const int* perm = static_cast<const int*>(H.L->Perm);
    for (int i = 0; i < size; ++i)
      if (perm[i] != i) return false;
    return true;
  }

  // L_S and D_S of the separator from the factor, and L_S D_S L_S^T.
  void extractTrailing(Half& H) {
    const int m = H.ownCount(), ns = separatorCount();
    const cholmod_factor* L = H.L;
    H.trailing.setZero(ns, ns);
    H.trailingD.setOnes(ns);
    const double* Lx = static_cast<const double*>(L->x);
    if (!L->is_super) {
      const int* Lp = static_cast<const int*>(L->p);
      const int* Li = static_cast<const int*>(L->i);
      const int* Lnz = static_cast<const int*>(L->nz);
      H.ownD.resize(L->is_ll ? 0 : m);
      for (int j = 0; j < m && !L->is_ll; ++j) H.ownD[j] = Lx[Lp[j]];
      for (int j = m; j < m + ns; ++j) {
        const int p0 = Lp[j], js = j - m;
        if (L->is_ll) H.trailing(js, js) = Lx[p0];
        else H.trailing(js, js) = 1.0, H.trailingD[js] = Lx[p0];
        for (int q = p0 + 1; q < p0 + Lnz[j]; ++q) H.trailing(Li[q] - m, js) = Lx[q];
      }
    } else {
      H.ownD.resize(0);
      const int* super = static_cast<const int*>(L->super);
      const int* pi = static_cast<const int*>(L->pi);
      const int* px = static_cast<const int*>(L->px);
      const int* rows = static_cast<const int*>(L->s);
      for (size_t sn = 0; sn < L->nsuper; ++sn) {
        const int k1 = super[sn], k2 = super[sn + 1];
        if (k2 <= m) continue;
        const int nsrow = pi[sn + 1] - pi[sn];
        for (int j = std::max(k1, m); j < k2; ++j)
          for (int r = j - k1; r < nsrow; ++r)
            H.trailing(rows[pi[sn] + r] - m, j - m) = Lx[px[sn] + size_t(j - k1) * size_t(nsrow) + size_t(r)];
      }
    }
    const Eigen::MatrixXd scaled = H.trailing * H.trailingD.asDiagonal();
    H.schurPart.resize(ns, ns);
    H.schurPart.noalias() = scaled.triangularView<Eigen::Lower>() * H.trailing.transpose();
  }

  bool factorizeHalf(const SpMat& lower, int h) {
    const SerialOpenMP serial;
    Half& H = half[h];
    double* x = static_cast<double*>(H.K->x);
    const double* values = lower.valuePtr();
    for (size_t e = 0; e < H.valueFrom.size(); ++e) x[e] = values[H.valueFrom[e]];
    if (!cholmod_factorize(H.K, H.L, &H.c) || H.c.status != CHOLMOD_OK || H.L->minor != H.L->n) return false;
    extractTrailing(H);
    // LDL^T runs through negative pivots: positive definite means D > 0.
    return (H.ownD.array() > 0.0).all() && (H.trailingD.array() > 0.0).all();
  }

  // Forward half solve: y = L^-1 [b_own; 0]; returns L_S y_S in `coupling`.
  Eigen::MatrixXd forward(const Eigen::MatrixXd& b, int h, Eigen::MatrixXd& coupling) const {
    const SerialOpenMP serial;
    const Half& H = half[h];
    const int m = H.ownCount(), ns = separatorCount();
    Eigen::MatrixXd r = Eigen::MatrixXd::Zero(m + ns, b.cols());
    for (int i = 0; i < m; ++i) r.row(i) = b.row(H.own[size_t(i)]);
    Eigen::MatrixXd y = solveWith(H, CHOLMOD_L, r);
    coupling.noalias() = H.trailing.triangularView<Eigen::Lower>() * y.bottomRows(ns);
    return y;
  }

  // Backward half solve: the own unknowns from y and the separator's x_S.
  void backward(Eigen::MatrixXd& y, const Eigen::MatrixXd& xs, int h, Eigen::MatrixXd& x) const {
    const SerialOpenMP serial;
    const Half& H = half[h];
    const int m = H.ownCount(), ns = separatorCount();
    if (H.ownD.size() == m)
      for (int i = 0; i < m; ++i) y.row(i) /= H.ownD[i];
    y.bottomRows(ns).noalias() = H.trailing.triangularView<Eigen::Lower>().transpose() * xs;
    const Eigen::MatrixXd u = solveWith(H, CHOLMOD_Lt, y);
    for (int i = 0; i < m; ++i) x.row(H.own[size_t(i)]) = u.row(i);
  }

  static Eigen::MatrixXd solveWith(const Half& H, int system, Eigen::MatrixXd& rhs) {
    cholmod_dense view = denseView(rhs);
    cholmod_common* c = const_cast<cholmod_common*>(&H.c); // CHOLMOD keeps workspace in it
    cholmod_dense* out = cholmod_solve(system, H.L, &view, c);
    if (!out) throw std::bad_alloc();
    Eigen::MatrixXd result = Eigen::Map<Eigen::MatrixXd>(static_cast<double*>(out->x), rhs.rows(), rhs.cols());
    cholmod_free_dense(&out, c);
    return result;
  }
};

TwoWayCholesky::TwoWayCholesky() : impl_(std::make_unique<Impl>()) {}
TwoWayCholesky::~TwoWayCholesky() = default;

bool TwoWayCholesky::analyze(const SpMat& lower) {
  Impl& m = *impl_;
  m.ready = false;
  m.n = int(lower.cols());
  if (m.n < kMinimumUnknowns) return false;
  m.part = splitByLevels(graphOf(lower));
  if (m.part.empty()) return false;
  m.separator.clear();
  m.separatorIndex.assign(size_t(m.n), -1);
  for (int v = 0; v < m.n; ++v)
    if (m.part[size_t(v)] == kSeparator) m.separatorIndex[size_t(v)] = int(m.separator.size()), m.separator.push_back(v);
  m.separatorEntries.clear();
  for (int c = 0; c < m.n; ++c)
    for (int p = lower.outerIndexPtr()[c]; p < lower.outerIndexPtr()[c + 1]; ++p) {
      const int r = lower.innerIndexPtr()[p];
      if (m.separatorIndex[size_t(r)] >= 0 && m.separatorIndex[size_t(c)] >= 0)
        m.separatorEntries.push_back({p, m.separatorIndex[size_t(r)], m.separatorIndex[size_t(c)]});
    }
  bool ok[2] = {false, false};
  inParallel([&] { ok[0] = m.analyzeHalf(lower, 0); }, [&] { ok[1] = m.analyzeHalf(lower, 1); });
  return m.ready = ok[0] && ok[1];
}

bool TwoWayCholesky::factorize(const SpMat& lower) {
  Impl& m = *impl_;
  if (!m.ready) throw std::logic_error("TwoWayCholesky::factorize before a successful analyze");
  bool ok[2] = {false, false};
  inParallel([&] { ok[0] = m.factorizeHalf(lower, 0); }, [&] { ok[1] = m.factorizeHalf(lower, 1); });
  if (!ok[0] || !ok[1]) return false;
  // Schur complement of the separator: (A_SS - S_0) + (A_SS - S_1) - A_SS.
  Eigen::MatrixXd s = m.half[0].schurPart + m.half[1].schurPart;
  const double* values = lower.valuePtr();
  for (const auto& e : m.separatorEntries) {
    s(e.row, e.col) -= values[e.value];
    if (e.row != e.col) s(e.col, e.row) -= values[e.value];
  }
  m.schur.compute(s);
  return m.schur.info() == Eigen::Success;
}

Eigen::MatrixXd TwoWayCholesky::solve(const Eigen::MatrixXd& b) const {
  const Impl& m = *impl_;
  Eigen::MatrixXd coupling[2], y[2];
  inParallel([&] { y[0] = m.forward(b, 0, coupling[0]); }, [&] { y[1] = m.forward(b, 1, coupling[1]); });
  Eigen::MatrixXd rs(m.separatorCount(), b.cols());
  for (int s = 0; s < m.separatorCount(); ++s) rs.row(s) = b.row(m.separator[size_t(s)]);
  rs += coupling[0] + coupling[1];
  const Eigen::MatrixXd xs = m.schur.solve(rs);
  Eigen::MatrixXd x(b.rows(), b.cols());
  inParallel([&] { m.backward(y[0], xs, 0, x); }, [&] { m.backward(y[1], xs, 1, x); });
  for (int s = 0; s < m.separatorCount(); ++s) x.row(m.separator[size_t(s)]) = xs.row(s);
  return x;
}

int TwoWayCholesky::halfSize(int half) const { return impl_->half[half].ownCount(); }
int TwoWayCholesky::separatorSize() const { return impl_->separatorCount(); }

} // namespace hepatica
