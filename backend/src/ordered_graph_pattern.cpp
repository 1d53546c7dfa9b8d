#include "ordered_graph_pattern.h"

#include <algorithm>
#include <string>

#include <cholmod.h>

#include "cairn/graph/error.h"

namespace cairn::internal {
namespace {

// Approximate minimum degree order of a graph given by its strict lower adjacency (column j:
// neighbours i > j, increasing): order[q] = the vertex eliminated q-th.
std::vector<int> MinimumDegreeOrder(int n, std::vector<int>& colptr, std::vector<int>& rows) {
  cholmod_common common;
  cholmod_start(&common);
  common.print = 0;
  cholmod_sparse A{};
  A.nrow = A.ncol = static_cast<std::size_t>(n);
  A.nzmax = rows.size();
  A.p = colptr.data();
  A.i = rows.data();
  A.stype = -1;
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_PATTERN;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  std::vector<int> order(n);
  const int ok = cholmod_amd(&A, nullptr, 0, order.data(), &common);
  const int status = common.status;
  cholmod_finish(&common);
  if (!ok)
    throw InputError("CHOLMOD's minimum-degree ordering of the pose graph failed (status " +
                     std::to_string(status) + ")");
  return order;
}

}  // namespace

OrderedGraphPattern OrderGraphPattern(int num_unknown, const std::vector<int>& ends_i,
                                      const std::vector<int>& ends_j) {
  const int m = num_unknown;
  const std::size_t num_edges = ends_i.size();
  OrderedGraphPattern p;
  p.rank.assign(m, 0);
  p.colptr.assign(m + 1, 0);
  p.edge_entry.assign(num_edges, -1);
  if (m == 0) return p;
  auto joins = [&](std::size_t k) {
    return ends_i[k] >= 0 && ends_j[k] >= 0 && ends_i[k] != ends_j[k];
  };

  // The graph by column, strict lower triangle: neighbours i > j of j, sorted and deduplicated.
  std::vector<int> start(m + 1, 0);
  for (std::size_t k = 0; k < num_edges; ++k)
    if (joins(k)) ++start[std::min(ends_i[k], ends_j[k]) + 1];
  for (int j = 0; j < m; ++j) start[j + 1] += start[j];
  std::vector<int> neighbours(start[m]), fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < num_edges; ++k)
    if (joins(k))
      neighbours[fill[std::min(ends_i[k], ends_j[k])]++] = std::max(ends_i[k], ends_j[k]);
  std::vector<int> colptr(m + 1, 0), rows;
  rows.reserve(neighbours.size());
  for (int j = 0; j < m; ++j) {
    const auto begin = neighbours.begin() + start[j], end = neighbours.begin() + start[j + 1];
    std::sort(begin, end);
    rows.insert(rows.end(), begin, std::unique(begin, end));
    colptr[j + 1] = static_cast<int>(rows.size());
  }

  const std::vector<int> order = MinimumDegreeOrder(m, colptr, rows);
  for (int q = 0; q < m; ++q) p.rank[order[q]] = q;

  // The strict upper triangle in that order.
  for (int j = 0; j < m; ++j)
    for (int q = colptr[j]; q < colptr[j + 1]; ++q)
      ++p.colptr[std::max(p.rank[j], p.rank[rows[q]]) + 1];
  for (int J = 0; J < m; ++J) p.colptr[J + 1] += p.colptr[J];
  p.rows.assign(p.colptr[m], 0);
  std::vector<int> next(p.colptr.begin(), p.colptr.end() - 1);
  for (int j = 0; j < m; ++j)
    for (int q = colptr[j]; q < colptr[j + 1]; ++q) {
      const int a = p.rank[j], b = p.rank[rows[q]];
      p.rows[next[std::max(a, b)]++] = std::min(a, b);
    }
  for (int J = 0; J < m; ++J)
    std::sort(p.rows.begin() + p.colptr[J], p.rows.begin() + p.colptr[J + 1]);
  for (std::size_t k = 0; k < num_edges; ++k) {
    if (!joins(k)) continue;
    const int a = p.rank[ends_i[k]], b = p.rank[ends_j[k]];
    const int lo = std::min(a, b), hi = std::max(a, b);
    const auto first = p.rows.begin() + p.colptr[hi], last = p.rows.begin() + p.colptr[hi + 1];
    p.edge_entry[k] = static_cast<int>(std::lower_bound(first, last, lo) - p.rows.begin());
  }
  return p;
}

}  // namespace cairn::internal
