// Over 400 lines: 2D and 3D share the rotation and translation systems.
// Chordal initialisation, Carlone et al. ICRA 2015 (see initialization.h).
//
// Both linear systems share one sparsity pattern, the graph of the unknown vertices: the
// translation Laplacian has it, the rotation system has it with every entry a D x D block, and one
// fill-reducing ordering serves both. 3D: assembled in CHOLMOD's compressed-column form (lower
// triangle), ordered by CHOLMOD's default analysis of the Laplacian, expanded block-wise for the
// rotations. 2D: factorised by the block Cholesky of block_cholesky.h (2 x 2 blocks for the
// rotations, scalars for the translations) in the graph's minimum-degree order, the same AMD order;
// at these sizes CHOLMOD's set-up per factorisation costs more than the factorisation.

#include <algorithm>
#include <string>
#include <vector>

#include <cholmod.h>
#include <Eigen/Core>
#include <Eigen/SVD>

#include "block_cholesky.h"
#include "cairn/backend/initialization.h"
#include "cairn/graph/error.h"
#include "ordered_graph_pattern.h"
#include "sqrt_information.h"

namespace cairn {
namespace {

// The graph's vertices by slot (their position in id order), each with its unknown index
// (0..m-1) or -1 for an anchor.
template <class PoseT>
class VertexIndex {
 public:
  VertexIndex(const BasicPoseGraph<PoseT>& graph, const std::set<VertexId>& anchors) {
    ids_.reserve(graph.vertices.size());
    for (const auto& entry : graph.vertices) ids_.push_back(entry.first);
    contiguous_ =
        ids_.empty() || ids_.back() - ids_.front() + 1 == static_cast<VertexId>(ids_.size());
    unknown_.resize(ids_.size());
    for (std::size_t s = 0; s < ids_.size(); ++s)
      unknown_[s] = anchors.count(ids_[s]) ? -1 : num_unknowns_++;
  }
  // Slot of `id`, -1 if the graph has no such vertex.
  int Slot(VertexId id) const {
    if (contiguous_) {
      if (ids_.empty() || id < ids_.front() || id > ids_.back()) return -1;
      return static_cast<int>(id - ids_.front());
    }
    const auto it = std::lower_bound(ids_.begin(), ids_.end(), id);
    return it != ids_.end() && *it == id ? static_cast<int>(it - ids_.begin()) : -1;
  }
  int Unknown(int slot) const { return unknown_[slot]; }
  int NumUnknowns() const { return num_unknowns_; }
  std::size_t NumSlots() const { return ids_.size(); }

 private:
  std::vector<VertexId> ids_;
  std::vector<int> unknown_;
  int num_unknowns_ = 0;
  bool contiguous_ = true;
};

// A constraint's end slots and unknown indices.
struct EdgeEnds {
  int slot_i, slot_j;
  int i, j;  // unknown indices, -1 for anchors
};

template <class PoseT>
std::vector<EdgeEnds> ResolveEdges(const BasicPoseGraph<PoseT>& graph,
                                   const VertexIndex<PoseT>& index) {
  std::vector<EdgeEnds> ends(graph.constraints.size());
  for (std::size_t k = 0; k < graph.constraints.size(); ++k) {
    const auto& c = graph.constraints[k];
    const int a = index.Slot(c.from), b = index.Slot(c.to);
    if (a < 0 || b < 0)
      throw InputError("constraint " + std::to_string(k) + " (" + std::to_string(c.from) + " -> " +
                       std::to_string(c.to) + ") refers to a missing vertex");
    ends[k] = {a, b, index.Unknown(a), index.Unknown(b)};
  }
  return ends;
}

// Throws InputError naming a vertex whose connected component holds no anchor (its systems would be
// singular; rounding can hide that from the factorisation).
template <class PoseT>
void CheckAnchored(const BasicPoseGraph<PoseT>& graph, const VertexIndex<PoseT>& index,
                   const std::vector<EdgeEnds>& edges) {
  std::vector<int> parent(index.NumSlots());
  for (std::size_t s = 0; s < parent.size(); ++s) parent[s] = static_cast<int>(s);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const EdgeEnds& e : edges) parent[find(e.slot_i)] = find(e.slot_j);
  std::vector<char> anchored(parent.size(), 0);
  for (std::size_t s = 0; s < parent.size(); ++s)
    if (index.Unknown(static_cast<int>(s)) < 0) anchored[find(static_cast<int>(s))] = 1;
  std::size_t s = 0;
  for (const auto& entry : graph.vertices) {
    if (!anchored[find(static_cast<int>(s++))])
      throw InputError("chordal initialisation: vertex " + std::to_string(entry.first) +
                       " is in a connected component without an anchor");
  }
}

// Lower triangle (diagonal included) of the graph of the unknown vertices, compressed by column:
// column j holds row j first, then its neighbours i > j in increasing order. offdiag[k] is the
// position of edge k's entry (max(i, j), min(i, j)), -1 if an end is an anchor or i == j.
struct VertexPattern {
  int n = 0;
  std::vector<int> colptr, rows, offdiag;
};

VertexPattern BuildPattern(int m, const std::vector<EdgeEnds>& edges) {
  VertexPattern p;
  p.n = m;
  std::vector<int> start(m + 1, 0);
  for (const EdgeEnds& e : edges)
    if (e.i >= 0 && e.j >= 0 && e.i != e.j) ++start[std::min(e.i, e.j) + 1];
  for (int j = 0; j < m; ++j) start[j + 1] += start[j] + 1;  // + 1: the diagonal
  std::vector<int> rows(start[m]), fill(start.begin(), start.end() - 1);
  for (int j = 0; j < m; ++j) rows[fill[j]++] = j;
  for (const EdgeEnds& e : edges)
    if (e.i >= 0 && e.j >= 0 && e.i != e.j) rows[fill[std::min(e.i, e.j)]++] = std::max(e.i, e.j);
  // Sort and deduplicate each column (parallel edges share an entry).
  p.colptr.assign(m + 1, 0);
  p.rows.reserve(rows.size());
  for (int j = 0; j < m; ++j) {
    const auto begin = rows.begin() + start[j], end = rows.begin() + start[j + 1];
    std::sort(begin + 1, end);
    p.rows.insert(p.rows.end(), begin, std::unique(begin, end));
    p.colptr[j + 1] = static_cast<int>(p.rows.size());
  }
  p.offdiag.assign(edges.size(), -1);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const EdgeEnds& e = edges[k];
    if (e.i < 0 || e.j < 0 || e.i == e.j) continue;
    const int col = std::min(e.i, e.j), row = std::max(e.i, e.j);
    const auto first = p.rows.begin() + p.colptr[col] + 1,
               last = p.rows.begin() + p.colptr[col + 1];
    p.offdiag[k] = static_cast<int>(std::lower_bound(first, last, row) - p.rows.begin());
  }
  return p;
}

// The pattern with every entry a D x D block (the diagonal blocks' lower triangles only): column
// D j + c holds rows D j + c .. D j + D - 1, then D i .. D i + D - 1 for every neighbour i > j.
template <int D>
struct BlockPattern {
  explicit BlockPattern(const VertexPattern& p) : base(p) {
    colptr.assign(D * p.n + 1, 0);
    for (int j = 0; j < p.n; ++j) {
      const int neighbours = p.colptr[j + 1] - p.colptr[j] - 1;
      for (int c = 0; c < D; ++c)
        colptr[D * j + c + 1] = colptr[D * j + c] + (D - c) + D * neighbours;
    }
    rows.resize(colptr.back());
    for (int j = 0; j < p.n; ++j)
      for (int c = 0; c < D; ++c) {
        int q = colptr[D * j + c];
        for (int r = c; r < D; ++r) rows[q++] = D * j + r;
        for (int k = p.colptr[j] + 1; k < p.colptr[j + 1]; ++k)
          for (int r = 0; r < D; ++r) rows[q++] = D * p.rows[k] + r;
      }
  }
  // Position of entry (r, c) of diagonal block j, r >= c.
  int Diagonal(int j, int r, int c) const { return colptr[D * j + c] + (r - c); }
  // Position of entry (r, c) of the off-diagonal block at base-pattern position k (column j).
  int OffDiagonal(int k, int j, int r, int c) const {
    return colptr[D * j + c] + (D - c) + D * (k - base.colptr[j] - 1) + r;
  }

  const VertexPattern& base;
  std::vector<int> colptr, rows;
};

// A CHOLMOD workspace; the factors it makes are freed with it.
class Cholmod {
 public:
  Cholmod() { cholmod_start(&common_); }
  ~Cholmod() {
    for (cholmod_factor* f : factors_) cholmod_free_factor(&f, &common_);
    cholmod_finish(&common_);
  }
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;

  // A symmetric matrix given by its lower triangle (values may be null: pattern only).
  static cholmod_sparse View(int n, std::vector<int>& colptr, std::vector<int>& rows,
                             double* values) {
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

  // Symbolic analysis with CHOLMOD's default choice of ordering, or with `perm` if given.
  cholmod_factor* Analyze(cholmod_sparse* A, std::vector<int>* perm) {
    if (perm != nullptr) {
      common_.nmethods = 1;
      common_.method[0].ordering = CHOLMOD_GIVEN;
    } else {
      common_.nmethods = 0;
    }
    cholmod_factor* f =
        cholmod_analyze_p(A, perm != nullptr ? perm->data() : nullptr, nullptr, 0, &common_);
    if (f == nullptr)
      throw InputError("chordal initialisation: CHOLMOD's analysis failed (status " +
                       std::to_string(common_.status) + ")");
    factors_.push_back(f);
    return f;
  }

  // Solves A X = B (A symmetric positive definite, analysed as f).
  Eigen::MatrixXd Solve(cholmod_sparse* A, cholmod_factor* f, Eigen::MatrixXd& B,
                        const char* what) {
    if (!cholmod_factorize(A, f, &common_) || f->minor < f->n)
      throw InputError(std::string("chordal initialisation: the ") + what +
                       " system is singular (a connected component without an anchor, or "
                       "constraints with zero information)");
    cholmod_dense b{};
    b.nrow = static_cast<std::size_t>(B.rows());
    b.ncol = static_cast<std::size_t>(B.cols());
    b.nzmax = b.nrow * b.ncol;
    b.d = b.nrow;
    b.x = B.data();
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, f, &b, &common_);
    if (x == nullptr)
      throw InputError(std::string("chordal initialisation: solving the ") + what +
                       " system failed");
    Eigen::MatrixXd X =
        Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x->x), B.rows(), B.cols());
    cholmod_free_dense(&x, &common_);
    if (!X.allFinite())
      throw InputError(std::string("chordal initialisation: solving the ") + what +
                       " system failed");
    return X;
  }

 private:
  cholmod_common common_;
  std::vector<cholmod_factor*> factors_;
};

template <int D>
Eigen::Matrix<double, D, D> ProjectToSO(const Eigen::Matrix<double, D, D>& M) {
  Eigen::JacobiSVD<Eigen::Matrix<double, D, D>> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix<double, D, D> S = Eigen::Matrix<double, D, D>::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) S(D - 1, D - 1) = -1.0;
  return svd.matrixU() * S * svd.matrixV().transpose();
}

// Rotation weight kappa and translation weight tau of a constraint (SE-Sync's rule).
double Kappa(const Constraint3& c) {
  return internal::RotationPrecision3(c.information.block<3, 3>(3, 3));
}
double Kappa(const Constraint2& c) {
  return c.information(2, 2) > 0.0 ? c.information(2, 2) : 1e-12;
}
template <class C>
double Tau(const C& c) {
  constexpr int D = C::Pose::kDimension;
  return internal::TranslationPrecision<D>(c.information.template block<D, D>(0, 0));
}

Eigen::Matrix3d MeasuredRotation(const Constraint3& c) { return c.T_from_to.rotation_matrix(); }
Eigen::Matrix2d MeasuredRotation(const Constraint2& c) { return c.T_from_to.rotation_matrix(); }

void SetRotation(Pose3& pose, const Eigen::Matrix3d& R) {
  pose.rotation = Eigen::Quaterniond(R).normalized();
}
void SetRotation(Pose2& pose, const Eigen::Matrix2d& R) {
  pose.theta = std::atan2(R(1, 0), R(0, 0));
}

// Solves H X = B for the unknown vertices' blocks (N rows each, in unknown order) with H given in
// `pattern`'s order; throws InputError naming `what` if H is not positive definite.
// Step 2 of both paths, the translations given the rotations: the weighted Laplacian L, through
// add_diagonal(v, w) (L_vv += w) and add_offdiagonal(e, w) (L_ij += w for edge e's ends i != j),
// and the right-hand side b, one column per coordinate (anchored ends move to b).
template <class PoseT, class AddDiagonal, class AddOffDiagonal>
void AssembleTranslations(
    const BasicPoseGraph<PoseT>& graph, const std::vector<EdgeEnds>& edges,
    const std::vector<Eigen::Matrix<double, PoseT::kDimension, PoseT::kDimension>>& rotation,
    const std::vector<PoseT*>& pose_of_slot, AddDiagonal add_diagonal,
    AddOffDiagonal add_offdiagonal, Eigen::MatrixXd& b) {
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto& c = graph.constraints[e];
    const double w = Tau(c);
    const int i = edges[e].i, j = edges[e].j;
    // t_j - t_i = R_i t~ =: d
    const Eigen::Matrix<double, PoseT::kDimension, 1> d =
        rotation[edges[e].slot_i] * c.T_from_to.translation;
    if (i >= 0) {
      add_diagonal(i, w);
      b.row(i) -= w * d.transpose();
    }
    if (j >= 0) {
      add_diagonal(j, w);
      b.row(j) += w * d.transpose();
    }
    if (i >= 0 && j >= 0) {
      if (i == j)
        add_diagonal(i, -2.0 * w);
      else
        add_offdiagonal(e, -w);
    } else if (i >= 0) {
      b.row(i) += w * pose_of_slot[edges[e].slot_j]->translation.transpose();
    } else if (j >= 0) {
      b.row(j) += w * pose_of_slot[edges[e].slot_i]->translation.transpose();
    }
  }
}

template <int N>
Eigen::MatrixXd SolveInOrder(const internal::OrderedGraphPattern& pattern,
                             internal::BlockCholesky<N>& cholesky,
                             const std::vector<double>& diagonal, const std::vector<double>& upper,
                             const Eigen::MatrixXd& B, const char* what) {
  if (!cholesky.Factorize(diagonal.data(), upper.data()))
    throw InputError(std::string("chordal initialisation: the ") + what +
                     " system is singular (a connected component without an anchor, or "
                     "constraints with zero information)");
  const int m = static_cast<int>(pattern.rank.size());
  Eigen::MatrixXd X(B.rows(), B.cols());
  std::vector<double> column(N * m);
  for (int c = 0; c < B.cols(); ++c) {
    for (int v = 0; v < m; ++v)
      for (int r = 0; r < N; ++r) column[N * pattern.rank[v] + r] = B(N * v + r, c);
    cholesky.Solve(column.data());
    for (int v = 0; v < m; ++v)
      for (int r = 0; r < N; ++r) X(N * v + r, c) = column[N * pattern.rank[v] + r];
  }
  if (!X.allFinite())
    throw InputError(std::string("chordal initialisation: solving the ") + what + " system failed");
  return X;
}

// The 2D systems (the same equations as the 3D code below, with D = 2) by block Cholesky.
void InitializeChordal2d(PoseGraph2& graph, const VertexIndex<Pose2>& index,
                         const std::vector<EdgeEnds>& edges, std::vector<Pose2*>& pose_of_slot,
                         std::vector<Eigen::Matrix2d>& rotation) {
  const int m = index.NumUnknowns();
  std::vector<int> ends_i(edges.size()), ends_j(edges.size());
  for (std::size_t e = 0; e < edges.size(); ++e) {
    ends_i[e] = edges[e].i;
    ends_j[e] = edges[e].j;
  }
  const internal::OrderedGraphPattern pattern = internal::OrderGraphPattern(m, ends_i, ends_j);
  const std::size_t entries = pattern.rows.size();

  // ---- 1. rotations: 2 x 2 blocks, column-major; diagonal blocks full.
  std::vector<double> diagonal(4 * m, 0.0), upper(4 * entries, 0.0);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(2 * m, 2);
  auto diagonal_block = [&](int v) {
    return Eigen::Map<Eigen::Matrix2d>(&diagonal[4 * pattern.rank[v]]);
  };
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto& c = graph.constraints[e];
    const double k = Kappa(c);
    const Eigen::Matrix2d R_measured = MeasuredRotation(c);
    const int i = edges[e].i, j = edges[e].j;
    for (int v : {i, j})
      if (v >= 0) diagonal_block(v) += k * Eigen::Matrix2d::Identity();
    if (i >= 0 && j >= 0) {
      if (i == j) {
        diagonal_block(i) -= k * (R_measured + R_measured.transpose());
      } else {
        // H_ij = -k R~ (rows of i, columns of j); stored as the block (earlier, later).
        Eigen::Map<Eigen::Matrix2d> H(&upper[4 * static_cast<std::size_t>(pattern.edge_entry[e])]);
        if (pattern.rank[i] < pattern.rank[j])
          H -= k * R_measured;
        else
          H -= k * R_measured.transpose();
      }
    } else if (i >= 0) {
      B.block<2, 2>(2 * i, 0) += k * R_measured * rotation[edges[e].slot_j].transpose();
    } else if (j >= 0) {
      B.block<2, 2>(2 * j, 0) += k * R_measured.transpose() * rotation[edges[e].slot_i].transpose();
    }
  }
  internal::BlockCholesky<2> rotation_cholesky(m, pattern.colptr, pattern.rows);
  const Eigen::MatrixXd X =
      SolveInOrder(pattern, rotation_cholesky, diagonal, upper, B, "rotation");
  for (std::size_t s = 0; s < index.NumSlots(); ++s) {
    const int v = index.Unknown(static_cast<int>(s));
    if (v < 0) continue;
    const Eigen::Matrix2d R = ProjectToSO<2>(X.block<2, 2>(2 * v, 0).transpose());
    SetRotation(*pose_of_slot[s], R);
    rotation[s] = R;
  }

  // ---- 2. translations: the weighted Laplacian, one column per coordinate.
  std::vector<double> laplacian_diagonal(m, 0.0), laplacian_upper(entries, 0.0);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(m, 2);
  AssembleTranslations(
      graph, edges, rotation, pose_of_slot,
      [&](int v, double w) { laplacian_diagonal[pattern.rank[v]] += w; },
      [&](std::size_t e, double w) { laplacian_upper[pattern.edge_entry[e]] += w; }, b);
  internal::BlockCholesky<1> translation_cholesky(m, pattern.colptr, pattern.rows);
  const Eigen::MatrixXd T = SolveInOrder(pattern, translation_cholesky, laplacian_diagonal,
                                         laplacian_upper, b, "translation");
  for (std::size_t s = 0; s < index.NumSlots(); ++s) {
    const int v = index.Unknown(static_cast<int>(s));
    if (v >= 0) pose_of_slot[s]->translation = T.row(v).transpose();
  }
}

// The 3D path: both systems through CHOLMOD (the pose graph's ordering, then its D x D blocks).
void InitializeChordal3d(PoseGraph3& graph, const VertexIndex<Pose3>& index,
                         const std::vector<EdgeEnds>& edges, std::vector<Pose3*>& pose_of_slot,
                         std::vector<Eigen::Matrix3d>& rotation) {
  constexpr int D = 3;
  using MatrixD = Eigen::Matrix3d;
  const int m = index.NumUnknowns();

  VertexPattern pattern = BuildPattern(m, edges);
  Cholmod cholmod;
  cholmod_sparse L_pattern = Cholmod::View(m, pattern.colptr, pattern.rows, nullptr);
  cholmod_factor* L_factor = cholmod.Analyze(&L_pattern, nullptr);
  const int* vertex_order = static_cast<const int*>(L_factor->Perm);

  // ---- 1. rotations. Unknown per vertex v and row c: r_v^c (D-vector), R_v = [r^0^T; ...].
  // Edge residual r_j^c - R~^T r_i^c, weight kappa: blocks H_ii += k I, H_jj += k I,
  // H_ij += -k R~, H_ji += -k R~^T. Anchored ends move to the right-hand side (one column per row
  // c).
  BlockPattern<D> block_pattern(pattern);
  std::vector<double> H_values(block_pattern.rows.size(), 0.0);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(D * m, D);
  // Adds M to block (bi, bj) of H, or M^T to (bj, bi): only the lower triangle is stored.
  auto add_block = [&](int bi, int bj, int k, const MatrixD& M) {
    for (int c = 0; c < D; ++c)
      for (int r = 0; r < D; ++r) {
        if (bi == bj) {
          if (r >= c) H_values[block_pattern.Diagonal(bi, r, c)] += M(r, c);
        } else if (bi > bj) {
          H_values[block_pattern.OffDiagonal(k, bj, r, c)] += M(r, c);
        } else {
          H_values[block_pattern.OffDiagonal(k, bi, r, c)] += M(c, r);
        }
      }
  };
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto& c = graph.constraints[e];
    const double k = Kappa(c);
    const MatrixD R_measured = MeasuredRotation(c);
    const int i = edges[e].i, j = edges[e].j;
    for (int v : {i, j})
      if (v >= 0)
        for (int r = 0; r < D; ++r) H_values[block_pattern.Diagonal(v, r, r)] += k;
    if (i >= 0 && j >= 0) {
      add_block(i, j, pattern.offdiag[e], -k * R_measured);
      if (i == j) add_block(j, i, -1, -k * R_measured.transpose());
    } else if (i >= 0) {
      // r_j known: gradient term for r_i is -k R~ r_j -> B_i += k R~ r_j  (r_j = row c of R_j)
      B.block<D, D>(D * i, 0) += k * R_measured * rotation[edges[e].slot_j].transpose();
    } else if (j >= 0) {
      B.block<D, D>(D * j, 0) += k * R_measured.transpose() * rotation[edges[e].slot_i].transpose();
    }
  }
  std::vector<int> block_order(D * m);
  for (int q = 0; q < m; ++q)
    for (int r = 0; r < D; ++r) block_order[D * q + r] = D * vertex_order[q] + r;
  cholmod_sparse H =
      Cholmod::View(D * m, block_pattern.colptr, block_pattern.rows, H_values.data());
  cholmod_factor* H_factor = cholmod.Analyze(&H, &block_order);
  const Eigen::MatrixXd X = cholmod.Solve(&H, H_factor, B, "rotation");
  for (std::size_t s = 0; s < index.NumSlots(); ++s) {
    const int v = index.Unknown(static_cast<int>(s));
    if (v < 0) continue;
    // Column c of X's block holds r_v^c, i.e. row c of R_v.
    const MatrixD R = ProjectToSO<D>(X.block<D, D>(D * v, 0).transpose());
    SetRotation(*pose_of_slot[s], R);
    rotation[s] = R;
  }

  // ---- 2. translations: weighted Laplacian in t, one column per coordinate.
  std::vector<double> L_values(pattern.rows.size(), 0.0);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(m, D);
  AssembleTranslations(
      graph, edges, rotation, pose_of_slot,
      [&](int v, double w) { L_values[pattern.colptr[v]] += w; },
      [&](std::size_t e, double w) { L_values[pattern.offdiag[e]] += w; }, b);
  cholmod_sparse L = Cholmod::View(m, pattern.colptr, pattern.rows, L_values.data());
  const Eigen::MatrixXd T = cholmod.Solve(&L, L_factor, b, "translation");
  for (std::size_t s = 0; s < index.NumSlots(); ++s) {
    const int v = index.Unknown(static_cast<int>(s));
    if (v >= 0) pose_of_slot[s]->translation = T.row(v).transpose();
  }
}

template <class PoseT>
void InitializeChordalImpl(BasicPoseGraph<PoseT>& graph, const std::set<VertexId>& anchors) {
  constexpr int D = PoseT::kDimension;
  using MatrixD = Eigen::Matrix<double, D, D>;
  const VertexIndex<PoseT> index(graph, anchors);
  const std::vector<EdgeEnds> edges = ResolveEdges(graph, index);
  const int m = index.NumUnknowns();
  if (m == 0) return;
  CheckAnchored(graph, index, edges);

  std::vector<PoseT*> pose_of_slot;
  pose_of_slot.reserve(index.NumSlots());
  for (auto& entry : graph.vertices) pose_of_slot.push_back(&entry.second);
  // Per vertex rotation (D x D); anchors keep theirs.
  std::vector<MatrixD> rotation(index.NumSlots());
  for (std::size_t s = 0; s < index.NumSlots(); ++s)
    rotation[s] = pose_of_slot[s]->rotation_matrix();
  if constexpr (D == 2)
    InitializeChordal2d(graph, index, edges, pose_of_slot, rotation);
  else
    InitializeChordal3d(graph, index, edges, pose_of_slot, rotation);
}

}  // namespace

template <class PoseT>
std::set<VertexId> GaugeVertices(const BasicPoseGraph<PoseT>& graph) {
  std::set<VertexId> gauge;
  for (VertexId id : graph.fixed)
    if (graph.HasVertex(id)) gauge.insert(id);
  for (const auto& component : ConnectedComponents(graph)) {
    bool anchored = false;
    for (VertexId id : component) anchored = anchored || gauge.count(id) != 0;
    if (!anchored && !component.empty()) gauge.insert(component.front());
  }
  return gauge;
}

template std::set<VertexId> GaugeVertices(const PoseGraph3&);
template std::set<VertexId> GaugeVertices(const PoseGraph2&);

void InitializeChordal(PoseGraph3& graph, const std::set<VertexId>& anchors) {
  InitializeChordalImpl(graph, anchors);
}
void InitializeChordal(PoseGraph2& graph, const std::set<VertexId>& anchors) {
  InitializeChordalImpl(graph, anchors);
}

}  // namespace cairn
