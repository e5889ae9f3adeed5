#pragma once

#include <visualization_msgs/msg/MarkerArray.h>

#include "core/pipeline/pipeline.h"

namespace pilesafe::services {

/// The namespaces of the decision's markers (docs/interfaces.md, "Markers").
inline constexpr const char* kObjectsNs = "objects";      ///< movable objects, coloured by p_safe
inline constexpr const char* kContainerNs = "container";  ///< static objects, grey and translucent
inline constexpr const char* kLabelsNs = "labels";        ///< each movable object's id and p_safe
inline constexpr const char* kSupportNs = "support";      ///< an arrow from supporter to supported
inline constexpr const char* kChosenNs = "chosen";        ///< the first candidate: an arrow and its name
inline constexpr const char* kStatusNs = "status";        ///< the decision's status, above the pile

/// One decision drawn for RViz2 and Foxglove, in `header`'s frame (the scan's world frame):
/// a DELETEALL first, so that the markers of the decision before vanish; then every object of
/// `graph` (its shape at its analysed pose: boxes as cubes, cylinders and barrels as cylinders,
/// other shapes as triangle lists), movable ones coloured from red (p_safe 0) to green
/// (p_safe 1), unexplained ones magenta, all grey when nothing was ranked (a refused scan);
/// a label each; an arrow for every direct support
/// relation, as opaque as it is probable; the first candidate marked with an arrow from above
/// and "remove <id>"; and the status with its reason. A graph that carries no objects (a
/// refused or withdrawn ranking) gives the DELETEALL and the status only.
/// @pre graph.objects is empty or matches graph.ids; the ranking indexes graph.ids.
visualization_msgs::msg::MarkerArray ToMarkersMsg(const SupportGraph& graph, const CandidateRanking& ranking,
                                                  const std_msgs::msg::Header& header);

}  // namespace pilesafe::services
