#include "core/detect/fpfh_ndt.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <tuple>
#include <unordered_map>

#include <fmt/format.h>
#include <pcl/console/print.h>
#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/registration/ia_ransac.h>
#include <pcl/registration/ndt.h>
#include <pcl/search/kdtree.h>

#include "core/common/input_error.h"
#include "core/geometry/convex_polyhedron.h"

namespace pilesafe {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using PointN = pcl::PointNormal;
using CloudN = pcl::PointCloud<PointN>;
using CloudXyz = pcl::PointCloud<pcl::PointXYZ>;
using Features = pcl::PointCloud<pcl::FPFHSignature33>;

// SAC-IA draws with std::rand(): one alignment at a time, each from its own seed.
std::mutex rand_mutex;

PointN MakePoint(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  PointN q;
  q.getVector3fMap() = p.cast<float>();
  q.getNormalVector3fMap() = n.cast<float>();
  q.curvature = 0.0f;
  return q;
}

// Points on the surface of a box or cylinder in its frame B, about `step` apart, with their
// outward normals.
CloudN::Ptr SampleSurface(const Shape& shape, double step) {
  auto cloud = std::make_shared<CloudN>();
  const auto count = [step](double length) { return std::max(1, static_cast<int>(std::lround(length / step))); };
  if (const auto* box = std::get_if<Box>(&shape)) {
    for (int a = 0; a < 3; ++a) {
      const int u = (a + 1) % 3;
      const int v = (a + 2) % 3;
      const int nu = count(box->size[u]);
      const int nv = count(box->size[v]);
      for (const double side : {-1.0, 1.0}) {
        for (int i = 0; i < nu; ++i) {
          for (int j = 0; j < nv; ++j) {
            Eigen::Vector3d p;
            p[a] = side * box->size[a] / 2.0;
            p[u] = ((i + 0.5) / nu - 0.5) * box->size[u];
            p[v] = ((j + 0.5) / nv - 0.5) * box->size[v];
            cloud->push_back(MakePoint(p, side * Eigen::Vector3d::Unit(a)));
          }
        }
      }
    }
  } else if (const auto* c = std::get_if<Cylinder>(&shape)) {
    const int around = std::max(8, count(2.0 * std::numbers::pi * c->radius));
    const int along = count(c->height);
    for (int k = 0; k < around; ++k) {
      const double t = 2.0 * std::numbers::pi * k / around;
      const Eigen::Vector3d radial(std::cos(t), std::sin(t), 0.0);
      for (int j = 0; j < along; ++j) {
        const double z = ((j + 0.5) / along - 0.5) * c->height;
        cloud->push_back(MakePoint(c->radius * radial + z * Eigen::Vector3d::UnitZ(), radial));
      }
    }
    for (double rho = step / 2.0; rho < c->radius; rho += step) {
      const int n = std::max(1, count(2.0 * std::numbers::pi * rho));
      for (int k = 0; k < n; ++k) {
        const double t = 2.0 * std::numbers::pi * k / n;
        for (const double side : {-1.0, 1.0}) {
          const Eigen::Vector3d p(rho * std::cos(t), rho * std::sin(t), side * c->height / 2.0);
          cloud->push_back(MakePoint(p, side * Eigen::Vector3d::UnitZ()));
        }
      }
    }
  } else {
    throw InputError(
        fmt::format("fpfh-ndt: a {} cannot be a template; boxes and cylinders only", ShapeKindName(shape)));
  }
  return cloud;
}

// Of the points of `cloud` (with finite normals), the one nearest the centre of each voxel of
// size `size`: the interest points.
std::vector<int> Keypoints(const CloudN& cloud, double size) {
  struct Best {
    int index = -1;
    double distance = 0.0;
  };
  std::unordered_map<std::int64_t, Best> cells;
  for (int i = 0; i < static_cast<int>(cloud.size()); ++i) {
    const PointN& q = cloud[static_cast<size_t>(i)];
    if (!std::isfinite(q.normal_x)) continue;
    const Eigen::Vector3d p = q.getVector3fMap().cast<double>() / size;
    const Eigen::Vector3d cell = p.array().floor();
    const auto key = (static_cast<std::int64_t>(cell.x()) & 0x1fffff) |
                     ((static_cast<std::int64_t>(cell.y()) & 0x1fffff) << 21) |
                     ((static_cast<std::int64_t>(cell.z()) & 0x1fffff) << 42);
    const double distance = (p - cell - Eigen::Vector3d::Constant(0.5)).squaredNorm();
    Best& best = cells[key];
    if (best.index < 0 || distance < best.distance) best = {i, distance};
  }
  std::vector<int> indices;
  indices.reserve(cells.size());
  for (const auto& [key, best] : cells) indices.push_back(best.index);
  std::sort(indices.begin(), indices.end());
  return indices;
}

// FPFH features at `keypoints` of `surface`, and the keypoints whose feature is finite.
std::pair<CloudN::Ptr, std::shared_ptr<Features>> Describe(const CloudN::Ptr& surface,
                                                           const std::vector<int>& keypoints, double radius) {
  auto points = std::make_shared<CloudN>();
  for (int i : keypoints) points->push_back((*surface)[static_cast<size_t>(i)]);
  pcl::FPFHEstimation<PointN, PointN, pcl::FPFHSignature33> fpfh;
  fpfh.setInputCloud(points);
  fpfh.setSearchSurface(surface);
  fpfh.setInputNormals(surface);
  fpfh.setSearchMethod(std::make_shared<pcl::search::KdTree<PointN>>());
  fpfh.setRadiusSearch(radius);
  Features features;
  fpfh.compute(features);
  auto kept_points = std::make_shared<CloudN>();
  auto kept_features = std::make_shared<Features>();
  for (size_t i = 0; i < features.size(); ++i) {
    const auto& h = features[i].histogram;
    if (!std::all_of(std::begin(h), std::end(h), [](float x) { return std::isfinite(x); })) continue;
    kept_points->push_back((*points)[i]);
    kept_features->push_back(features[i]);
  }
  return {kept_points, kept_features};
}

struct Template {
  Shape shape;
  CloudN::Ptr surface;  // dense, in B
  CloudN::Ptr keypoints;
  std::shared_ptr<Features> features;
  double circumradius = 0.0;
};

Template MakeTemplate(const Shape& shape, const FpfhNdtSettings& s) {
  Template t;
  t.shape = shape;
  t.surface = SampleSurface(shape, s.voxel);
  for (const auto& p : *t.surface) {
    t.circumradius = std::max(t.circumradius, static_cast<double>(p.getVector3fMap().norm()));
  }
  std::tie(t.keypoints, t.features) =
      Describe(t.surface, Keypoints(*t.surface, s.template_keypoint_voxel), s.feature_radius);
  return t;
}

// Signed distance of `q` (in B) from the shape's surface, negative inside; exact inside and
// near the faces, which is all the scoring asks of it.
double SignedDistance(const Shape& shape, const Eigen::Vector3d& q) {
  if (const auto* box = std::get_if<Box>(&shape)) return (q.cwiseAbs() - box->size / 2.0).maxCoeff();
  const auto& c = std::get<Cylinder>(shape);
  return std::max(std::hypot(q.x(), q.y()) - c.radius, std::abs(q.z()) - c.height / 2.0);
}

struct Hypothesis {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  std::vector<int> inliers;  // indices into the scene
  int inside = 0;
};

Hypothesis Score(const Template& t, const Eigen::Isometry3d& X_WB, const CloudXyz& scene,
                 const std::vector<char>& alive, const FpfhNdtSettings& s) {
  Hypothesis h;
  h.X_WB = X_WB;
  const Eigen::Isometry3d X_BW = X_WB.inverse();
  const double reach = t.circumradius + s.inlier_distance;
  for (size_t i = 0; i < scene.size(); ++i) {
    if (!alive[i]) continue;
    const Eigen::Vector3d q = X_BW * scene[i].getVector3fMap().cast<double>();
    if (q.squaredNorm() > reach * reach) continue;
    const double d = SignedDistance(t.shape, q);
    if (std::abs(d) < s.inlier_distance) {
      h.inliers.push_back(static_cast<int>(i));
    } else if (d < -2.0 * s.inlier_distance) {
      ++h.inside;
    }
  }
  return h;
}

// Whether an object of template t at X_WB can be there: no deeper than `tolerance` in the
// container's walls, floor or ceiling, its centre not inside an accepted object, and no
// accepted object's centre inside it.
bool Plausible(const Template& t, const Eigen::Isometry3d& X_WB, const std::vector<ConvexPolyhedron>& walls,
               const std::vector<std::pair<const Template*, Eigen::Isometry3d>>& accepted, double tolerance) {
  const Eigen::Vector3d centre = X_WB.translation();
  for (const auto& q : *t.surface) {
    if (!OutsideWalls(X_WB * q.getVector3fMap().cast<double>(), walls, -tolerance)) return false;
  }
  for (const auto& [other, X_WO] : accepted) {
    if (SignedDistance(other->shape, X_WO.inverse() * centre) < 0.0 ||
        SignedDistance(t.shape, X_WB.inverse() * X_WO.translation()) < 0.0) {
      return false;
    }
  }
  return true;
}

// The template's points that face the sensor at the pose T (B to W).
CloudXyz::Ptr FacingPoints(const Template& t, const Eigen::Matrix4f& T, const Eigen::Vector3d& eye_W) {
  auto facing = std::make_shared<CloudXyz>();
  const Eigen::Matrix3f R = T.topLeftCorner<3, 3>();
  const Eigen::Vector3f p = T.topRightCorner<3, 1>();
  const Eigen::Vector3f eye = eye_W.cast<float>();
  for (const auto& q : *t.surface) {
    const Eigen::Vector3f x = R * q.getVector3fMap() + p;
    if ((R * q.getNormalVector3fMap()).dot(eye - x) > 0.0f) facing->push_back(pcl::PointXYZ(q.x, q.y, q.z));
  }
  return facing;
}

// 3D-NDT from the rough pose T, aligning the template's sensor-facing side (the side a scan
// can see) to the scene; the side is chosen again after a first alignment.
Eigen::Matrix4f FineAlign(const Template& t, Eigen::Matrix4f T, const CloudXyz::Ptr& scene,
                          const Eigen::Vector3d& eye_W, const FpfhNdtSettings& s) {
  pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ> ndt;
  ndt.setTransformationEpsilon(1e-6);
  ndt.setStepSize(s.ndt_step);
  ndt.setMaximumIterations(s.ndt_iterations);
  ndt.setInputTarget(scene);
  for (int pass = 0; pass < 2; ++pass) {
    ndt.setResolution(static_cast<float>(pass == 0 ? 3.0 * s.ndt_resolution : s.ndt_resolution));
    const CloudXyz::Ptr facing = FacingPoints(t, T, eye_W);
    if (facing->size() < 10) break;
    ndt.setInputSource(facing);
    CloudXyz aligned;
    ndt.align(aligned, T);
    if (!ndt.hasConverged() || !ndt.getFinalTransformation().allFinite()) break;
    T = ndt.getFinalTransformation();
  }
  return T;
}

}  // namespace

DetectionResult DetectByFpfhNdt(const WorldCloud& cloud, const std::vector<SceneObject>& container,
                                const FpfhNdtSettings& settings) {
  CheckCloud(cloud);
  // NDT prints to stderr when a remaining scene is too sparse for its cells; that alignment
  // then fails, which the search handles. Set once: PCL's console level is the process's.
  [[maybe_unused]] static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  const FpfhNdtSettings& s = settings;
  const std::vector<ConvexPolyhedron> walls = ContainerWalls(container);
  std::vector<Template> templates;
  for (const auto& shape : s.catalogue.empty() ? DefaultCatalogue() : s.catalogue) {
    templates.push_back(MakeTemplate(shape, s));
  }
  DetectionResult result;
  for (const auto& q : cloud.points_W) result.returns += q.allFinite() ? 1 : 0;

  // The scene: the points inside the container on a voxel grid, their normals towards the
  // sensor, FPFH features at interest points.
  auto raw = std::make_shared<CloudXyz>();
  for (const auto& p : PointsInsideContainer(cloud, walls, s.crop_margin, s.noise_sigma0, s.noise_sigma2)) {
    raw->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  }
  auto scene = std::make_shared<CloudXyz>();
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(raw);
  grid.setLeafSize(static_cast<float>(s.voxel), static_cast<float>(s.voxel), static_cast<float>(s.voxel));
  grid.filter(*scene);
  result.kept = static_cast<int>(scene->size());
  result.unexplained = result.kept;
  if (scene->size() < static_cast<size_t>(s.min_inliers)) return result;

  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> normals;
  normals.setInputCloud(scene);
  normals.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  normals.setRadiusSearch(s.normal_radius);
  const Eigen::Vector3f eye = cloud.X_WS.p_WB.cast<float>();
  normals.setViewPoint(eye.x(), eye.y(), eye.z());
  pcl::PointCloud<pcl::Normal> scene_normals;
  normals.compute(scene_normals);
  auto scene_n = std::make_shared<CloudN>();
  pcl::concatenateFields(*scene, scene_normals, *scene_n);
  const std::vector<int> scene_keys = Keypoints(*scene_n, s.keypoint_voxel);
  auto [key_points, key_features] = Describe(scene_n, scene_keys, s.feature_radius);
  // Each kept keypoint is a scene point; find which, to know when it is explained.
  pcl::KdTreeFLANN<pcl::PointXYZ> scene_tree;
  scene_tree.setInputCloud(scene);
  std::vector<int> key_scene_index;
  for (const auto& k : *key_points) {
    pcl::Indices index(1);
    std::vector<float> d2(1);
    scene_tree.nearestKSearch(pcl::PointXYZ(k.x, k.y, k.z), 1, index, d2);
    key_scene_index.push_back(index[0]);
  }

  std::vector<char> alive(scene->size(), 1);
  std::vector<std::pair<const Template*, Eigen::Isometry3d>> accepted;
  int misses = 0;
  std::uint64_t search = 0;
  while (misses < s.max_misses && static_cast<int>(result.objects.size()) < s.max_objects) {
    auto target = std::make_shared<CloudN>();
    auto target_features = std::make_shared<Features>();
    for (size_t k = 0; k < key_points->size(); ++k) {
      if (!alive[static_cast<size_t>(key_scene_index[k])]) continue;
      target->push_back((*key_points)[k]);
      target_features->push_back((*key_features)[k]);
    }
    auto remaining = std::make_shared<CloudXyz>();
    for (size_t i = 0; i < scene->size(); ++i) {
      if (alive[i]) remaining->push_back((*scene)[i]);
    }
    if (target->size() < 10 || remaining->size() < static_cast<size_t>(s.min_inliers)) break;

    std::optional<std::pair<const Template*, Hypothesis>> best;
    for (const auto& t : templates) {
      pcl::SampleConsensusInitialAlignment<PointN, PointN, pcl::FPFHSignature33> sac;
      sac.setInputSource(t.keypoints);
      sac.setSourceFeatures(t.features);
      sac.setInputTarget(target);
      sac.setTargetFeatures(target_features);
      sac.setMinSampleDistance(static_cast<float>(s.sac_min_sample_distance));
      // SAC-IA's truncated error compares squared distances with this threshold.
      sac.setMaxCorrespondenceDistance(s.sac_max_correspondence * s.sac_max_correspondence);
      sac.setMaximumIterations(s.sac_iterations);
      sac.setNumberOfSamples(3);
      sac.setCorrespondenceRandomness(5);
      CloudN rough;
      {
        const std::lock_guard lock(rand_mutex);
        std::srand(static_cast<unsigned>(s.seed * 7919 + search));
        sac.align(rough);
      }
      Eigen::Matrix4f T = sac.getFinalTransformation();

      T = FineAlign(t, T, remaining, cloud.X_WS.p_WB, s);
      Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
      X_WB.linear() = Eigen::Quaterniond(T.topLeftCorner<3, 3>().cast<double>()).normalized().toRotationMatrix();
      X_WB.translation() = T.topRightCorner<3, 1>().cast<double>();
      Hypothesis h = Score(t, X_WB, *scene, alive, s);
      const bool acceptable = static_cast<int>(h.inliers.size()) >= s.min_inliers &&
                              h.inside <= s.max_inside_share * static_cast<double>(h.inliers.size()) &&
                              Plausible(t, X_WB, walls, accepted, 2.0 * s.inlier_distance);
      if (acceptable && (!best || h.inliers.size() > best->second.inliers.size())) best.emplace(&t, std::move(h));
    }
    ++search;
    if (!best) {
      ++misses;
      continue;
    }
    misses = 0;
    const auto& [t, h] = *best;
    accepted.emplace_back(t, h.X_WB);
    // The object explains the points near its surface and those inside it, within twice the
    // inlier distance: what a slightly wrong pose leaves of it must not start another search.
    const Eigen::Isometry3d X_BW = h.X_WB.inverse();
    for (size_t i = 0; i < scene->size(); ++i) {
      if (alive[i] &&
          SignedDistance(t->shape, X_BW * (*scene)[i].getVector3fMap().cast<double>()) < 2.0 * s.inlier_distance) {
        alive[i] = 0;
        --result.unexplained;
      }
    }

    // Confidence: the share of the template's sensor-facing points with a scene point near.
    int facing = 0, near = 0;
    for (const auto& p : *t->surface) {
      const Eigen::Vector3d x = h.X_WB * p.getVector3fMap().cast<double>();
      const Eigen::Vector3d n = h.X_WB.linear() * p.getNormalVector3fMap().cast<double>();
      if (n.dot(cloud.X_WS.p_WB - x) <= 0.0) continue;
      ++facing;
      pcl::Indices index(1);
      std::vector<float> d2(1);
      const pcl::PointXYZ query(static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z()));
      if (scene_tree.nearestKSearch(query, 1, index, d2) > 0 && d2[0] < 4.0 * s.inlier_distance * s.inlier_distance) {
        ++near;
      }
    }
    DetectedObject object;
    object.shape = t->shape;
    object.pose.p_WB = h.X_WB.translation();
    object.pose.q_WB = Eigen::Quaterniond(h.X_WB.linear()).normalized();
    object.pose_covariance = DiagonalPoseCovariance(s.inlier_distance, 2.0 * kDeg);
    object.confidence = facing > 0 ? static_cast<double>(near) / facing : 0.0;
    object.points = static_cast<int>(h.inliers.size());
    object.from_catalogue = true;
    result.objects.push_back(std::move(object));
  }
  return result;
}

}  // namespace pilesafe
