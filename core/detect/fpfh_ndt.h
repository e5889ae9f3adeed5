#pragma once

#include <cstdint>
#include <vector>

#include "core/detect/detector.h"

namespace pilesafe {

/// The thesis' pose estimator FPFH-NDT-PE (chapter 3), the baseline pilesafe's detector is
/// measured against (docs/design.md, "Detector"). A template cloud is sampled from each
/// catalogue shape; FPFH features of template and scene at voxel-grid interest points; PCL's
/// SAC-IA aligns them roughly and PCL's 3D-NDT finely, on the template's side that faces the
/// sensor. Run as a detector of many objects: the template with the most inliers is accepted
/// when it is plausible (not seen through, not in the container's walls, not inside an object
/// already accepted), the scene points near and inside it are taken out, and the search goes
/// on until `max_misses` searches in a row accept nothing. Metres, W frame.
struct FpfhNdtSettings {
  double crop_margin = 0.03;  ///< metres: points nearer the container's surfaces are dropped
  /// The sensor's range noise σ(r) = noise_sigma0 + noise_sigma2·r², as DetectorSettings';
  /// points within 3σ(r) of the container's surfaces are dropped too.
  double noise_sigma0 = 0.001;
  double noise_sigma2 = 0.0027;
  double voxel = 0.02;           ///< metres: the scene's and the template's point spacing
  double keypoint_voxel = 0.05;  ///< metres: interest points, a voxel grid of this size
  /// metres: the template's interest points, over which SAC-IA also scores each hypothesis
  double template_keypoint_voxel = 0.08;
  double normal_radius = 0.05;           ///< metres
  double feature_radius = 0.15;          ///< metres: FPFH neighbourhood
  int sac_iterations = 500;              ///< SAC-IA hypotheses per template and search
  double sac_min_sample_distance = 0.1;  ///< metres between SAC-IA's three samples
  double sac_max_correspondence = 0.05;  ///< metres: SAC-IA's truncated error
  int ndt_iterations = 30;               ///< per pass
  double ndt_resolution = 0.10;          ///< metres: NDT's cell in its second pass (three times it in the first)
  double ndt_step = 0.1;                 ///< metres: NDT's largest line-search step
  double inlier_distance = 0.015;        ///< metres off the aligned shape's surface that it explains
  int min_inliers = 100;                 ///< scene points (at `voxel` spacing) an accepted object explains
  /// An alignment is refused when more scene points than this share of its inliers lie deeper
  /// than 2 × inlier_distance inside the shape: the sensor saw through it.
  double max_inside_share = 0.2;
  int max_misses = 3;
  int max_objects = 100;
  std::vector<Shape> catalogue;  ///< the templates; DefaultCatalogue() when empty
  std::uint64_t seed = 1;        ///< SAC-IA's random draws
};

/// Objects of the catalogue in `cloud` by FPFH-NDT-PE; `container` as for DetectObjects. The
/// result's `surfaces` is 0 and `found_surfaces` empty; `kept` counts the points inside the
/// container at `voxel` spacing, `unexplained` those no object explains. Each object gets a
/// confidence (the share of its sensor-facing template points near a scene point) and a
/// covariance of σ = inlier_distance per axis and 2° per angle: the method measures none.
/// Deterministic for a given seed. Thread-safe: SAC-IA's draws come from the C library's
/// rand(), so the alignments of concurrent calls take turns.
/// @throws InputError as DetectObjects.
DetectionResult DetectByFpfhNdt(const WorldCloud& cloud, const std::vector<SceneObject>& container,
                                const FpfhNdtSettings& settings = {});

}  // namespace pilesafe
