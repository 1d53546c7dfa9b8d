#include "se2_normal_equations.h"

#include <algorithm>

#include "cairn/graph/error.h"

namespace cairn::internal {
namespace {

// A CHOLMOD view of a symmetric matrix stored by its lower triangle (values null: pattern only).
cholmod_sparse LowerView(int n, std::vector<int>& colptr, std::vector<int>& rows, double* values) {
  cholmod_sparse A{};
  A.nrow = A.ncol = static_cast<std::size_t>(n);
  A.nzmax = rows.size();
  A.p = colptr.data();
  A.i = rows.data();
  A.x = values;
  A.stype = -1;
  A.itype = CHOLMOD_INT;
  A.xtype = values != nullptr ? CHOLMOD_REAL : CHOLMOD_PATTERN;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  return A;
}

cholmod_sparse UpperView(int n, std::vector<int>& colptr, std::vector<int>& rows, double* values) {
  cholmod_sparse A = LowerView(n, colptr, rows, values);
  A.stype = 1;
  return A;
}

std::string StatusText(const cholmod_common& common) {
  return "CHOLMOD status " + std::to_string(common.status);
}

}  // namespace

Se2NormalEquations::Se2NormalEquations(int num_free, const std::vector<int>& ends_i,
                                       const std::vector<int>& ends_j)
    : num_free_(num_free), ends_i_(ends_i), ends_j_(ends_j) {
  cholmod_start(&common_);
  common_.print = 0;  // failures are reported through the return values

  // The pose graph of the free poses, lower triangle by column: neighbours[j] = {i > j}.
  const int m = num_free_;
  const std::size_t num_edges = ends_i_.size();
  std::vector<int> start(m + 1, 0);
  for (std::size_t k = 0; k < num_edges; ++k) {
    const int a = ends_i_[k], b = ends_j_[k];
    if (a >= 0 && b >= 0) ++start[std::min(a, b) + 1];
  }
  for (int j = 0; j < m; ++j) start[j + 1] += start[j];
  std::vector<int> neighbours(start[m]), fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < num_edges; ++k) {
    const int a = ends_i_[k], b = ends_j_[k];
    if (a >= 0 && b >= 0) neighbours[fill[std::min(a, b)]++] = std::max(a, b);
  }
  // Sorted and deduplicated (repeated constraints share a block): vertex pattern with diagonal.
  std::vector<int> vertex_colptr(m + 1, 0), vertex_rows;
  vertex_rows.reserve(neighbours.size() + m);
  for (int j = 0; j < m; ++j) {
    const auto begin = neighbours.begin() + start[j], end = neighbours.begin() + start[j + 1];
    std::sort(begin, end);
    vertex_rows.push_back(j);
    vertex_rows.insert(vertex_rows.end(), begin, std::unique(begin, end));
    vertex_colptr[j + 1] = static_cast<int>(vertex_rows.size());
  }

  gradient_.assign(3 * m, 0.0);
  rhs_.assign(3 * m, 0.0);
  rank_.assign(m, 0);
  colptr_.assign(3 * m + 1, 0);
  if (m == 0) return;

  // Minimum-degree ordering of the pose graph.
  cholmod_sparse vertex_pattern = LowerView(m, vertex_colptr, vertex_rows, nullptr);
  std::vector<int> vertex_order(m);
  if (!cholmod_amd(&vertex_pattern, nullptr, 0, vertex_order.data(), &common_)) {
    const std::string status = StatusText(common_);
    cholmod_finish(&common_);
    throw InputError("sparse Levenberg-Marquardt: CHOLMOD's ordering failed (" + status + ")");
  }
  for (int q = 0; q < m; ++q) rank_[vertex_order[q]] = q;

  // Upper triangle in that order, by block column J: the neighbours I < J (3 rows each, in
  // increasing order), then the diagonal block's rows 3 J .. 3 J + c of column 3 J + c.
  std::vector<std::vector<int>> earlier(m);
  for (int j = 0; j < m; ++j)
    for (int p = vertex_colptr[j] + 1; p < vertex_colptr[j + 1]; ++p) {
      const int a = rank_[j], b = rank_[vertex_rows[p]];
      earlier[std::max(a, b)].push_back(std::min(a, b));
    }
  for (auto& list : earlier) std::sort(list.begin(), list.end());
  for (int J = 0; J < m; ++J) {
    const int count = static_cast<int>(earlier[J].size());
    for (int c = 0; c < 3; ++c) colptr_[3 * J + c + 1] = colptr_[3 * J + c] + 3 * count + c + 1;
  }
  rows_.resize(colptr_.back());
  for (int J = 0; J < m; ++J)
    for (int c = 0; c < 3; ++c) {
      int q = colptr_[3 * J + c];
      for (int I : earlier[J])
        for (int r = 0; r < 3; ++r) rows_[q++] = 3 * I + r;
      for (int r = 0; r <= c; ++r) rows_[q++] = 3 * J + r;
    }
  offdiag_.assign(3 * num_edges, -1);
  for (std::size_t k = 0; k < num_edges; ++k) {
    const int a = ends_i_[k], b = ends_j_[k];
    if (a < 0 || b < 0) continue;
    const int lo = std::min(rank_[a], rank_[b]), hi = std::max(rank_[a], rank_[b]);
    const auto& list = earlier[hi];
    const int q = static_cast<int>(std::lower_bound(list.begin(), list.end(), lo) - list.begin());
    for (int c = 0; c < 3; ++c) offdiag_[3 * k + c] = colptr_[3 * hi + c] + 3 * q;
  }
  values_.assign(rows_.size(), 0.0);
  damped_.assign(rows_.size(), 0.0);

  common_.nmethods = 1;
  common_.method[0].ordering = CHOLMOD_NATURAL;
  common_.postorder = 0;  // keep the order as given: no permuted copy per factorisation
  cholmod_sparse pattern = UpperView(3 * m, colptr_, rows_, nullptr);
  factor_ = cholmod_analyze(&pattern, &common_);
  if (factor_ == nullptr) {
    const std::string status = StatusText(common_);
    cholmod_finish(&common_);
    throw InputError("sparse Levenberg-Marquardt: CHOLMOD's analysis failed (" + status + ")");
  }
}

Se2NormalEquations::~Se2NormalEquations() {
  cholmod_free_dense(&solution_, &common_);
  cholmod_free_dense(&workspace_y_, &common_);
  cholmod_free_dense(&workspace_e_, &common_);
  cholmod_free_factor(&factor_, &common_);
  cholmod_finish(&common_);
}

void Se2NormalEquations::SetZero() {
  std::fill(values_.begin(), values_.end(), 0.0);
  std::fill(gradient_.begin(), gradient_.end(), 0.0);
}

void Se2NormalEquations::Add(std::size_t k, const double* r, const double* J_i, const double* J_j) {
  const int ends[2] = {ends_i_[k], ends_j_[k]};
  const double* J[2] = {J_i, J_j};
  // Row-major: J[e][3 * row + column].
  for (int e = 0; e < 2; ++e) {
    const int v = ends[e];
    if (v < 0) continue;
    const double* A = J[e];
    for (int c = 0; c < 3; ++c) {
      gradient_[3 * v + c] += A[c] * r[0] + A[3 + c] * r[1] + A[6 + c] * r[2];
      double* column = &values_[DiagonalEntry(v, 0, c)];
      for (int row = 0; row <= c; ++row)
        column[row] += A[row] * A[c] + A[3 + row] * A[3 + c] + A[6 + row] * A[6 + c];
    }
  }
  if (ends[0] < 0 || ends[1] < 0) return;
  // Block (earlier end, later end) = J_earlier^T J_later.
  const bool i_first = rank_[ends[0]] < rank_[ends[1]];
  const double* Lo = i_first ? J_i : J_j;
  const double* Hi = i_first ? J_j : J_i;
  for (int c = 0; c < 3; ++c) {
    double* column = &values_[offdiag_[3 * k + c]];
    for (int row = 0; row < 3; ++row)
      column[row] += Lo[row] * Hi[c] + Lo[3 + row] * Hi[3 + c] + Lo[6 + row] * Hi[6 + c];
  }
}

void Se2NormalEquations::Diagonal(std::vector<double>& diagonal) const {
  diagonal.resize(3 * num_free_);
  for (int v = 0; v < num_free_; ++v)
    for (int c = 0; c < 3; ++c) diagonal[3 * v + c] = values_[DiagonalEntry(v, c, c)];
}

bool Se2NormalEquations::SolveDamped(const std::vector<double>& damping, std::vector<double>& y,
                                     std::string* why) {
  const int n = NumUnknowns();
  y.resize(n);
  if (n == 0) return true;
  std::copy(values_.begin(), values_.end(), damped_.begin());
  for (int v = 0; v < num_free_; ++v)
    for (int c = 0; c < 3; ++c) damped_[DiagonalEntry(v, c, c)] += damping[3 * v + c];
  cholmod_sparse A = UpperView(n, colptr_, rows_, damped_.data());
  if (!cholmod_factorize(&A, factor_, &common_) || common_.status != CHOLMOD_OK ||
      factor_->minor < factor_->n) {
    if (why)
      *why = common_.status == CHOLMOD_NOT_POSDEF || factor_->minor < factor_->n
                 ? "the damped normal equations are not positive definite"
                 : "CHOLMOD's factorisation failed (" + StatusText(common_) + ")";
    return false;
  }
  cholmod_dense b{};
  b.nrow = static_cast<std::size_t>(n);
  b.ncol = 1;
  b.nzmax = b.nrow;
  b.d = b.nrow;
  for (int v = 0; v < num_free_; ++v)
    for (int c = 0; c < 3; ++c) rhs_[3 * rank_[v] + c] = gradient_[3 * v + c];
  b.x = rhs_.data();
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  if (!cholmod_solve2(CHOLMOD_A, factor_, &b, nullptr, &solution_, nullptr, &workspace_y_,
                      &workspace_e_, &common_)) {
    if (why) *why = "CHOLMOD's solve failed (" + StatusText(common_) + ")";
    return false;
  }
  const double* x = static_cast<const double*>(solution_->x);
  for (int v = 0; v < num_free_; ++v)
    for (int c = 0; c < 3; ++c) y[3 * v + c] = x[3 * rank_[v] + c];
  return true;
}

}  // namespace cairn::internal
