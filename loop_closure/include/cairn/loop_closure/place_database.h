#pragma once
// The places seen so far (one or several robots) and the search for candidates: every face of a
// query place looks up its nearest faces in signature space (face_matching.h, a nanoflann
// kd-tree), each neighbour that passes CompareFaces votes for its place, and the places with the
// most votes are the candidates. Places of the query's own robot within the last N keyframes or
// D metres of travelled path are left out.
#include <cstddef>
#include <memory>
#include <vector>

#include "cairn/loop_closure/face_matching.h"
#include "cairn/loop_closure/place.h"

namespace cairn {

struct PlaceSearchOptions {
  FaceMatchOptions face;
  int neighbours_per_face = 30;  // kd-tree neighbours looked at per query face, >= 1
  // The query's own robot: places within this many keyframes or metres of path are not
  // candidates (both apply).
  int exclude_recent_keyframes = 10;
  double exclude_recent_path_m = 1.0;
  int min_face_matches = 2;  // distinct query faces with an accepted match in the place
  int max_candidates = 5;    // the best by votes
};

/// Whether `place` is in the recent past of `query` (same robot, within
/// exclude_recent_keyframes or exclude_recent_path_m, or not older than it).
bool ExcludedAsRecent(const Place& query, const Place& place, const PlaceSearchOptions& options);

/// One face correspondence: query face index, place face index, and their comparison.
struct FaceCorrespondence {
  int query_face = 0;
  int place_face = 0;
  FaceMatch match;
};

struct PlaceCandidate {
  std::size_t place = 0;  // index into the database
  double votes = 0.0;     // sum over the correspondences of (1 - combined disparity)
  int matched_query_faces = 0;
  std::vector<FaceCorrespondence> correspondences;
};

class PlaceDatabase {
 public:
  PlaceDatabase();
  ~PlaceDatabase();
  PlaceDatabase(PlaceDatabase&&) noexcept;
  PlaceDatabase& operator=(PlaceDatabase&&) noexcept;

  /// Adds a place; returns its index. Its faces become searchable at once.
  std::size_t Add(Place place);
  std::size_t size() const;
  const Place& at(std::size_t index) const;
  std::size_t FaceCount() const;

  /// The candidates for `query` (not itself in the database, or left out as recent), best
  /// first.
  std::vector<PlaceCandidate> Candidates(const Place& query,
                                         const PlaceSearchOptions& options = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn
