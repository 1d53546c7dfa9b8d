#pragma once
// Reading and writing pose graphs in the g2o text format.
//
// Supported lines (whitespace-separated fields; spaces, tabs and CRLF line ends are accepted):
//
//   VERTEX_SE3:QUAT id x y z qx qy qz qw         T_world_vertex, metres, quaternion w last
//   EDGE_SE3:QUAT i j x y z qx qy qz qw I(21)    T_i_j, then the upper triangle of the 6x6
//                                               information, row-major, order [t, R]
//   VERTEX_SE2 id x y theta                      T_world_vertex, metres, radians
//   EDGE_SE2 i j dx dy dtheta I(6)               T_i_j, then the upper triangle of the 3x3
//                                               information, row-major, order [x, y, theta]
//   FIX id [id ...]                              vertices held constant (BasicPoseGraph::fixed)
//
// Blank lines and lines whose first non-blank character is '#' are skipped. A file holds either
// 2D (SE2) or 3D (SE3:QUAT) content, never both. The information matrix is stored as given
// (symmetric, in Cairn's tangent order [translation, rotation], which is g2o's); edge quaternions
// are normalised; Pose2 angles are wrapped to (-pi, pi].
//
// Constraint kinds: g2o has none. The rule used: an edge between consecutive ids
// (|to - from| == 1) is ConstraintKind::kOdometry, any other edge is ConstraintKind::kLoop.
// Every constraint gets robot 0.
//
// Edge-only files (no VERTEX line at all, e.g. CSAIL.g2o, manhattan.g2o): every vertex an edge
// refers to is created, and initial poses are set with InitializeFromSpanningTree(graph,
// {smallest id}); the smallest id stays at the identity.

#include <cstddef>
#include <iosfwd>
#include <string>

#include "cairn/graph/pose_graph.h"

namespace cairn {

// What the reader does with an indefinite (or asymmetric) information matrix, e.g. cubicle.g2o's
// 5021 matrices with large translation-rotation cross terms.
enum class IndefiniteInformation {
  kRepair,  // replace it by the nearest PSD matrix (RepairToPositiveSemiDefinite) and count it
  kKeep,    // keep it as written and count it: SE-Sync's objective reads only the diagonal
            // blocks, which the repair would change (its certified optimum is for the raw file)
  kReject,  // ParseError naming the line
};

struct G2oReadOptions {
  // false: an unknown tag is a ParseError naming the line. true: the line is skipped and counted
  // in G2oReadReport::unknown_tags_skipped.
  bool skip_unknown_tags = false;
  IndefiniteInformation indefinite_information = IndefiniteInformation::kRepair;
  // g2o has no edge kinds. Rule used: an edge between consecutive ids (|to - from| == 1) is
  // ConstraintKind::kOdometry, any other is kLoop.
};

struct G2oReadReport {
  int dimension = 0;              // 2 or 3
  std::size_t vertices_read = 0;  // VERTEX lines
  std::size_t edges_read = 0;     // EDGE lines (== graph.constraints.size())
  std::size_t fixed_read = 0;     // ids on FIX lines (distinct ids end up in graph.fixed)
  std::size_t unknown_tags_skipped = 0;
  std::size_t information_indefinite = 0;  // indefinite (or asymmetric) matrices found
  std::size_t information_repaired = 0;    // of those, clamped to PSD (kRepair)
  std::size_t vertices_initialized = 0;    // edge-only files: vertices created from edges
  std::size_t reversed_edges = 0;          // edges with from > to (kept as they are)
  // Edges whose ordered (from, to) pair appeared on an earlier line. They are kept: every line
  // is a measurement.
  std::size_t duplicate_edges = 0;
};

struct G2oFile {
  AnyPoseGraph graph;
  G2oReadReport report;
};

// Reads the g2o file at `path` (messages name `path`).
//
// Throws InputError if the file cannot be opened, and ParseError ("FILE:LINE: message") on bad
// content, never returning a partial graph. Bad content is: an unknown tag (unless
// options.skip_unknown_tags), too few or too many fields, a field that is not a number (or, for
// ids, not an integer), NaN or infinite values, a quaternion whose norm differs from 1 by more
// than 1e-2 (smaller deviations are normalised), 2D and 3D lines in one file, a vertex id defined
// twice, an edge from a vertex to itself, an edge or FIX naming a vertex that has no VERTEX line
// (in an edge-only file: that no edge refers to), an indefinite information matrix when
// options.indefinite_information == kReject, and a file with no vertices and no edges ("empty"; the
// line is the number of lines read).
G2oFile ReadG2o(const std::string& path, const G2oReadOptions& options = {});

// As ReadG2o, from a stream; `name` stands for the file in messages.
G2oFile ParseG2o(std::istream& in, const std::string& name, const G2oReadOptions& options = {});

// Writes `graph` in the g2o format: all vertices by increasing id, then one FIX line if any vertex
// is fixed, then the edges in order. Doubles are written in the shortest form that reads back
// exactly, so ReadG2o(WriteG2o(g)) reproduces g bit for bit provided that: quaternions are unit
// (within 1e-14 in squared norm; the reader normalises others), Pose2 angles are in (-pi, pi],
// information matrices are symmetric PSD, and constraint kinds follow the rule above with robot 0
// (g2o stores neither). Only the upper triangle of each information matrix is written.
//
// Throws InputError if the file cannot be written or a value is NaN or infinite (the reader
// would reject it).
void WriteG2o(const std::string& path, const PoseGraph3& graph);
void WriteG2o(const std::string& path, const PoseGraph2& graph);
void WriteG2o(const std::string& path, const AnyPoseGraph& graph);
void WriteG2o(std::ostream& out, const PoseGraph3& graph);
void WriteG2o(std::ostream& out, const PoseGraph2& graph);

}  // namespace cairn
