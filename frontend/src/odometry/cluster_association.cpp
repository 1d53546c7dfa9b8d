// The guided second pass of the cluster association, after the registration (registration.h).
#include <utility>

#include "cairn/frontend/registration.h"
#include "cairn/frontend/visual_odometry.h"
#include "stage_clock.h"

namespace cairn {

void AssociateClustersWithMotion(const ProcessedFrame& reference, const ProcessedFrame& current,
                                 const OdometryOptions& options, RegistrationResult* result,
                                 OdometryStageTimes* times) {
  if (!options.guided_cluster_matching || !result->converged() || !result->matches.clusters) return;
  const auto start = internal::StageClock::now();
  ClusterMatchResult guided = MatchClustersWithMotion(
      current.features, current.clusters, reference.features, reference.clusters,
      result->T_reference_current, reference.frame.camera, *result->matches.clusters,
      options.guided_matching);
  result->matches.appearance_clusters = std::move(result->matches.clusters);
  result->matched_clusters = static_cast<int>(guided.clusters.size());
  result->matches.clusters = std::move(guided);
  result->matches.cluster_inliers.reset();
  times->match += internal::MillisecondsSince(start);
}

}  // namespace cairn
