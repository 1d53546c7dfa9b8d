#pragma once
// The sparsity pattern of a pose graph's normal equations over its unknown vertices, in the
// elimination order CHOLMOD's approximate minimum degree gives the graph: what the block
// Cholesky factorisations (block_cholesky.h) of the sparse Levenberg-Marquardt engine and of the
// 2D chordal initialisation take. Internal.

#include <vector>

namespace cairn::internal {

struct OrderedGraphPattern {
  std::vector<int> rank;  // per unknown vertex: its position in the elimination order
  // Strict upper triangle in that order, by column: column J lists the rows I < J of the
  // vertices it shares a constraint with, increasing (repeated constraints share an entry).
  std::vector<int> colptr, rows;
  // Per constraint: its entry in `rows`; -1 when an end is not unknown (-1) or both ends agree.
  std::vector<int> edge_entry;
};

// `ends_i`, `ends_j`: per constraint, the unknown indices (0..num_unknown-1) of its ends, -1 for a
// known (fixed) end. Throws InputError if CHOLMOD cannot order the graph.
OrderedGraphPattern OrderGraphPattern(int num_unknown, const std::vector<int>& ends_i,
                                      const std::vector<int>& ends_j);

}  // namespace cairn::internal
