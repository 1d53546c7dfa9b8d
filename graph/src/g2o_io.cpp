// Over 400 lines: the reader and writer share the 2D and 3D records' tags and formats.
#include "cairn/graph/g2o_io.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <ostream>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "cairn/graph/error.h"
#include "cairn/graph/information.h"

namespace cairn {
namespace {

constexpr std::string_view kVertexSe3 = "VERTEX_SE3:QUAT";
constexpr std::string_view kEdgeSe3 = "EDGE_SE3:QUAT";
constexpr std::string_view kVertexSe2 = "VERTEX_SE2";
constexpr std::string_view kEdgeSe2 = "EDGE_SE2";
constexpr std::string_view kFix = "FIX";

// Quaternions whose norm differs from 1 by more than this are rejected.
constexpr double kQuaternionNormTolerance = 1e-2;
// Quaternions with |squared norm - 1| up to this are unit up to round-off and kept bit-exactly
// (so that written files read back exactly); others are normalised.
constexpr double kUnitSquaredNormSlack = 1e-14;

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string Quoted(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  out.append(s.substr(0, kMax));
  if (s.size() > kMax) out += "...";
  out += "'";
  return out;
}

// Name of field `index` (0-based, after the tag) of a line with the given tag, for messages.
std::string FieldName(std::string_view tag, std::size_t index) {
  static const char* const kSe3Pose[] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
  static const char* const kSe2Pose[] = {"x", "y", "theta"};
  const bool is_edge = tag == kEdgeSe3 || tag == kEdgeSe2;
  const bool is_3d = tag == kEdgeSe3 || tag == kVertexSe3;
  if (tag == kFix) return "id";
  const std::size_t num_ids = is_edge ? 2 : 1;
  if (index < num_ids) return is_edge ? (index == 0 ? "from id" : "to id") : "id";
  index -= num_ids;
  const std::size_t pose_size = is_3d ? 7 : 3;
  if (index < pose_size) {
    return is_3d ? kSe3Pose[index] : (is_edge ? std::string("d") : std::string()) + kSe2Pose[index];
  }
  index -= pose_size;
  // Upper triangle, row-major.
  const int n = is_3d ? 6 : 3;
  for (int r = 0; r < n; ++r) {
    for (int c = r; c < n; ++c) {
      if (index == 0) return "information(" + std::to_string(r) + "," + std::to_string(c) + ")";
      --index;
    }
  }
  return "extra";
}

template <class PoseT>
struct GraphBuilder {
  using Graph = BasicPoseGraph<PoseT>;
  Graph graph;
  std::vector<int> edge_lines;  // parallel to graph.constraints
};

class Parser {
 public:
  Parser(std::string_view text, std::string name, const G2oReadOptions& options)
      : text_(text), name_(std::move(name)), options_(options) {}

  G2oFile Run() {
    const char* p = text_.data();
    const char* const end = p + text_.size();
    ReserveEdges();
    int line = 0;
    while (p < end) {
      ++line;
      const char* eol = static_cast<const char*>(std::memchr(p, '\n', end - p));
      if (eol == nullptr) eol = end;
      Tokenize(p, eol);
      p = eol == end ? end : eol + 1;
      if (tokens_.empty() || tokens_[0].front() == '#') continue;
      ParseLine(line);
    }
    return Finish(line);
  }

 private:
  [[noreturn]] void Fail(int line, const std::string& message) const {
    throw ParseError(name_, line, message);
  }

  // Reserves room for the constraints (about 400 bytes each in 3D): counts lines starting with 'E'.
  void ReserveEdges() {
    std::size_t edges = 0;
    const char* p = text_.data();
    const char* const end = p + text_.size();
    if (p < end && *p == 'E') ++edges;
    while ((p = static_cast<const char*>(std::memchr(p, '\n', end - p))) != nullptr) {
      if (++p == end) break;
      if (*p == 'E') ++edges;
    }
    if (text_.find(kEdgeSe3) != std::string_view::npos) {
      g3_.graph.constraints.reserve(edges);
    } else {
      g2_.graph.constraints.reserve(edges);
    }
    pairs_.reserve(edges);
  }

  void Tokenize(const char* p, const char* end) {
    tokens_.clear();
    while (true) {
      while (p < end && IsBlank(*p)) ++p;
      if (p == end) return;
      const char* start = p;
      while (p < end && !IsBlank(*p)) ++p;
      tokens_.emplace_back(start, static_cast<std::size_t>(p - start));
    }
  }

  void ParseLine(int line) {
    const std::string_view tag = tokens_[0];
    if (tag == kVertexSe3) {
      SetDimension(3, line, tag);
      ParseVertex3(line);
    } else if (tag == kEdgeSe3) {
      SetDimension(3, line, tag);
      ParseEdge(line, &g3_);
    } else if (tag == kVertexSe2) {
      SetDimension(2, line, tag);
      ParseVertex2(line);
    } else if (tag == kEdgeSe2) {
      SetDimension(2, line, tag);
      ParseEdge(line, &g2_);
    } else if (tag == kFix) {
      ParseFix(line);
    } else if (options_.skip_unknown_tags) {
      ++report_.unknown_tags_skipped;
    } else {
      Fail(line, "unknown tag " + Quoted(tag) +
                     " (expected VERTEX_SE3:QUAT, EDGE_SE3:QUAT, VERTEX_SE2, EDGE_SE2 or FIX)");
    }
  }

  void SetDimension(int dimension, int line, std::string_view tag) {
    if (report_.dimension == 0) {
      report_.dimension = dimension;
      dimension_line_ = line;
    } else if (report_.dimension != dimension) {
      Fail(line, "mixed 2D and 3D content: " + std::string(tag) + " is " +
                     std::to_string(dimension) + "D but line " + std::to_string(dimension_line_) +
                     " is " + std::to_string(report_.dimension) + "D");
    }
  }

  void ExpectFieldCount(int line, std::size_t expected, const char* layout) const {
    const std::size_t found = tokens_.size() - 1;
    if (found == expected) return;
    Fail(line, std::string(tokens_[0]) + " needs " + std::to_string(expected) + " fields (" +
                   layout + "), found " + std::to_string(found) + ": too " +
                   (found < expected ? "few" : "many") + " fields");
  }

  // Field `index` counts from 1 after the tag.
  double Double(int line, std::size_t index) const {
    const std::string_view token = tokens_[index];
    const char* b = token.data();
    const char* e = b + token.size();
    if (e - b > 1 && *b == '+' && b[1] != '-') ++b;  // std::from_chars rejects a leading '+'
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(b, e, value);
    if (ec == std::errc::result_out_of_range && ptr == e) {
      Fail(line, FieldDescription(index) + " is out of the range of double: " + Quoted(token));
    }
    if (ec != std::errc() || ptr != e) {
      Fail(line, FieldDescription(index) + " is not a number: " + Quoted(token));
    }
    if (!std::isfinite(value)) {
      Fail(line, FieldDescription(index) + " is not finite: " + Quoted(token));
    }
    return value;
  }

  VertexId Id(int line, std::size_t index) const {
    const std::string_view token = tokens_[index];
    const char* b = token.data();
    const char* e = b + token.size();
    if (e - b > 1 && *b == '+' && b[1] != '-') ++b;
    VertexId value = 0;
    const auto [ptr, ec] = std::from_chars(b, e, value);
    if (ec != std::errc() || ptr != e) {
      Fail(line, FieldDescription(index) + " is not an integer vertex id: " + Quoted(token));
    }
    return value;
  }

  std::string FieldDescription(std::size_t index) const {
    return "field " + std::to_string(index) + " (" + FieldName(tokens_[0], index - 1) + ") of " +
           std::string(tokens_[0]);
  }

  // Reads qx qy qz qw from fields first..first+3.
  Eigen::Quaterniond Quaternion(int line, std::size_t first) const {
    const double x = Double(line, first), y = Double(line, first + 1);
    const double z = Double(line, first + 2), w = Double(line, first + 3);
    Eigen::Quaterniond q(w, x, y, z);
    const double squared_norm = q.squaredNorm();
    const double norm = std::sqrt(squared_norm);
    if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
      Fail(line, "quaternion (" + std::string(tokens_[first]) + " " +
                     std::string(tokens_[first + 1]) + " " + std::string(tokens_[first + 2]) + " " +
                     std::string(tokens_[first + 3]) + ") has norm " + std::to_string(norm) +
                     ", which differs from 1 by more than 1e-2");
    }
    if (std::abs(squared_norm - 1.0) > kUnitSquaredNormSlack) q.coeffs() /= norm;
    return q;
  }

  void AddVertexLine(int line, VertexId id) {
    const auto [it, inserted] = vertex_lines_.emplace(id, line);
    if (!inserted) {
      Fail(line, "duplicate vertex id " + std::to_string(id) + " (first defined on line " +
                     std::to_string(it->second) + ")");
    }
    ++report_.vertices_read;
  }

  void ParseVertex3(int line) {
    ExpectFieldCount(line, 8, "id x y z qx qy qz qw");
    const VertexId id = Id(line, 1);
    const Eigen::Vector3d t(Double(line, 2), Double(line, 3), Double(line, 4));
    const Eigen::Quaterniond q = Quaternion(line, 5);
    AddVertexLine(line, id);
    g3_.graph.vertices.emplace_hint(g3_.graph.vertices.end(), id, Pose3(q, t));
  }

  void ParseVertex2(int line) {
    ExpectFieldCount(line, 4, "id x y theta");
    const VertexId id = Id(line, 1);
    const Pose2 pose(Double(line, 2), Double(line, 3), Double(line, 4));
    AddVertexLine(line, id);
    g2_.graph.vertices.emplace_hint(g2_.graph.vertices.end(), id, pose);
  }

  Pose3 Measurement(int line, Pose3* /*tag*/) const {
    const Eigen::Vector3d t(Double(line, 3), Double(line, 4), Double(line, 5));
    return Pose3(Quaternion(line, 6), t);
  }
  Pose2 Measurement(int line, Pose2* /*tag*/) const {
    return Pose2(Double(line, 3), Double(line, 4), Double(line, 5));
  }

  template <class PoseT>
  void ParseEdge(int line, GraphBuilder<PoseT>* builder) {
    constexpr int n = PoseT::kTangentDim;
    constexpr std::size_t pose_fields = n == 6 ? 7 : 3;
    constexpr std::size_t info_fields = n * (n + 1) / 2;
    ExpectFieldCount(line, 2 + pose_fields + info_fields,
                     n == 6 ? "i j x y z qx qy qz qw and 21 information entries"
                            : "i j dx dy dtheta and 6 information entries");
    BasicConstraint<PoseT> c;
    c.from = Id(line, 1);
    c.to = Id(line, 2);
    if (c.from == c.to) {
      Fail(line, "edge from vertex " + std::to_string(c.from) + " to itself");
    }
    c.T_from_to = Measurement(line, static_cast<PoseT*>(nullptr));
    std::size_t field = 3 + pose_fields;
    for (int r = 0; r < n; ++r) {
      for (int col = r; col < n; ++col) {
        const double value = Double(line, field++);
        c.information(r, col) = value;
        c.information(col, r) = value;
      }
    }
    auto repaired = c.information;
    if (RepairToPositiveSemiDefinite(repaired)) {
      ++report_.information_indefinite;
      if (options_.indefinite_information == IndefiniteInformation::kReject) {
        const Eigen::SelfAdjointEigenSolver<typename BasicConstraint<PoseT>::Information> solver(
            c.information, Eigen::EigenvaluesOnly);
        Fail(line, "information matrix of edge " + std::to_string(c.from) + " -> " +
                       std::to_string(c.to) +
                       " is not positive semi-definite (smallest eigenvalue " +
                       std::to_string(solver.eigenvalues()(0)) + ")");
      }
      if (options_.indefinite_information == IndefiniteInformation::kRepair) {
        c.information = repaired;
        ++report_.information_repaired;
      }
    }
    c.kind = (c.to - c.from == 1 || c.from - c.to == 1) ? ConstraintKind::kOdometry
                                                        : ConstraintKind::kLoop;
    if (c.from > c.to) ++report_.reversed_edges;
    pairs_.emplace_back(c.from, c.to);
    builder->graph.constraints.push_back(c);
    builder->edge_lines.push_back(line);
    ++report_.edges_read;
  }

  void ParseFix(int line) {
    if (tokens_.size() < 2) Fail(line, "FIX needs at least 1 field (a vertex id): too few fields");
    for (std::size_t k = 1; k < tokens_.size(); ++k) {
      fixed_.emplace_back(Id(line, k), line);
      ++report_.fixed_read;
    }
  }

  template <class PoseT>
  void FinishGraph(GraphBuilder<PoseT>* builder) {
    auto& graph = builder->graph;
    const bool edge_only = report_.vertices_read == 0;
    if (edge_only) {
      for (const auto& c : graph.constraints) {
        graph.vertices.emplace(c.from, PoseT::Identity());
        graph.vertices.emplace(c.to, PoseT::Identity());
      }
    }
    // The first bad reference by line: an edge or FIX naming a vertex that does not exist.
    int bad_line = std::numeric_limits<int>::max();
    std::string message;
    for (std::size_t k = 0; k < graph.constraints.size(); ++k) {
      const auto& c = graph.constraints[k];
      const VertexId missing = !graph.HasVertex(c.from) ? c.from : c.to;
      if (graph.HasVertex(missing)) continue;
      bad_line = builder->edge_lines[k];
      message = "edge " + std::to_string(c.from) + " -> " + std::to_string(c.to) + ": vertex " +
                std::to_string(missing) + " is missing (no VERTEX line)";
      break;
    }
    for (const auto& [id, fix_line] : fixed_) {
      if (graph.HasVertex(id)) {
        graph.fixed.insert(id);
        continue;
      }
      if (fix_line < bad_line) {
        bad_line = fix_line;
        message = "FIX of unknown vertex " + std::to_string(id) +
                  (edge_only ? " (no edge refers to it)" : " (no VERTEX line)");
      }
      break;
    }
    if (!message.empty()) Fail(bad_line, message);

    if (edge_only) {
      report_.vertices_initialized = graph.vertices.size();
      InitializeFromSpanningTree(graph, {graph.vertices.begin()->first});
    }
  }

  G2oFile Finish(int line_count) {
    if (report_.vertices_read == 0 && report_.edges_read == 0) {
      Fail(line_count, "empty file: no vertices and no edges");
    }
    std::sort(pairs_.begin(), pairs_.end());
    const auto distinct = std::unique(pairs_.begin(), pairs_.end()) - pairs_.begin();
    report_.duplicate_edges = pairs_.size() - static_cast<std::size_t>(distinct);

    G2oFile result;
    if (report_.dimension == 3) {
      FinishGraph(&g3_);
      result.graph = std::move(g3_.graph);
    } else {
      FinishGraph(&g2_);
      result.graph = std::move(g2_.graph);
    }
    result.report = report_;
    return result;
  }

  std::string_view text_;
  std::string name_;
  G2oReadOptions options_;
  G2oReadReport report_;
  int dimension_line_ = 0;
  std::vector<std::string_view> tokens_;
  GraphBuilder<Pose3> g3_;
  GraphBuilder<Pose2> g2_;
  std::unordered_map<VertexId, int> vertex_lines_;
  std::vector<std::pair<VertexId, VertexId>> pairs_;
  std::vector<std::pair<VertexId, int>> fixed_;  // (id, line)
};

// ---- writer ----

void AppendDouble(std::string* out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

void AppendId(std::string* out, VertexId id) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), id);
  out->append(buffer, result.ptr);
}

template <class Derived>
void AppendValues(std::string* out, const Eigen::DenseBase<Derived>& values) {
  for (Eigen::Index k = 0; k < values.size(); ++k) {
    out->push_back(' ');
    AppendDouble(out, values.derived().data()[k]);
  }
}

void AppendPose(std::string* out, const Pose3& pose) {
  AppendValues(out, pose.translation);
  AppendValues(out, pose.rotation.coeffs());  // x y z w
}

void AppendPose(std::string* out, const Pose2& pose) {
  AppendValues(out, pose.translation);
  out->push_back(' ');
  AppendDouble(out, pose.theta);
}

bool IsFinite(const Pose3& pose) {
  return pose.translation.allFinite() && pose.rotation.coeffs().allFinite();
}
bool IsFinite(const Pose2& pose) {
  return pose.translation.allFinite() && std::isfinite(pose.theta);
}

template <class PoseT>
void WriteGraph(std::ostream& out, const BasicPoseGraph<PoseT>& graph) {
  constexpr bool is_3d = PoseT::kDimension == 3;
  const std::string_view vertex_tag = is_3d ? kVertexSe3 : kVertexSe2;
  const std::string_view edge_tag = is_3d ? kEdgeSe3 : kEdgeSe2;
  std::string text;
  text.reserve(graph.vertices.size() * (is_3d ? 200 : 80) +
               graph.constraints.size() * (is_3d ? 600 : 200));
  for (const auto& [id, pose] : graph.vertices) {
    if (!IsFinite(pose)) {
      throw InputError("cannot write g2o: vertex " + std::to_string(id) +
                       " has a NaN or infinite value");
    }
    text.append(vertex_tag);
    text.push_back(' ');
    AppendId(&text, id);
    AppendPose(&text, pose);
    text.push_back('\n');
  }
  if (!graph.fixed.empty()) {
    text.append(kFix);
    for (VertexId id : graph.fixed) {
      text.push_back(' ');
      AppendId(&text, id);
    }
    text.push_back('\n');
  }
  constexpr int n = PoseT::kTangentDim;
  for (const auto& c : graph.constraints) {
    if (!IsFinite(c.T_from_to) || !c.information.allFinite()) {
      throw InputError("cannot write g2o: edge " + std::to_string(c.from) + " -> " +
                       std::to_string(c.to) + " has a NaN or infinite value");
    }
    text.append(edge_tag);
    text.push_back(' ');
    AppendId(&text, c.from);
    text.push_back(' ');
    AppendId(&text, c.to);
    AppendPose(&text, c.T_from_to);
    for (int r = 0; r < n; ++r) {
      for (int col = r; col < n; ++col) {
        text.push_back(' ');
        AppendDouble(&text, c.information(r, col));
      }
    }
    text.push_back('\n');
  }
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) throw InputError("cannot write g2o: the output stream failed");
}

template <class Graph>
void WriteFile(const std::string& path, const Graph& graph) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out.is_open()) {
    throw InputError("cannot open g2o file '" + path + "' for writing: " + std::strerror(errno));
  }
  WriteGraph(out, graph);
  out.close();
  if (!out) throw InputError("cannot write g2o file '" + path + "'");
}

}  // namespace

G2oFile ParseG2o(std::istream& in, const std::string& name, const G2oReadOptions& options) {
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof(chunk)) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError(name + ": read error");
  return Parser(text, name, options).Run();
}

G2oFile ReadG2o(const std::string& path, const G2oReadOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError("cannot open g2o file '" + path + "': it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in.is_open()) {
    throw InputError("cannot open g2o file '" + path + "': " + std::strerror(errno));
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size < 0 || !in) {  // not seekable (a pipe): read in chunks
    in.clear();
    return ParseG2o(in, path, options);
  }
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), size);
  if (in.gcount() != size) throw InputError("cannot read g2o file '" + path + "'");
  return Parser(text, path, options).Run();
}

void WriteG2o(std::ostream& out, const PoseGraph3& graph) { WriteGraph(out, graph); }
void WriteG2o(std::ostream& out, const PoseGraph2& graph) { WriteGraph(out, graph); }
void WriteG2o(const std::string& path, const PoseGraph3& graph) { WriteFile(path, graph); }
void WriteG2o(const std::string& path, const PoseGraph2& graph) { WriteFile(path, graph); }
void WriteG2o(const std::string& path, const AnyPoseGraph& graph) {
  std::visit([&path](const auto& g) { WriteFile(path, g); }, graph);
}

}  // namespace cairn
