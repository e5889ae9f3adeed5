#include "core/learn/icso_decider.h"

#include <fmt/format.h>

#include "core/common/data_dir.h"
#include "core/common/input_error.h"

namespace pilesafe {

std::filesystem::path DefaultModelFile() { return DataDir() / "models" / "support_random_forest.json"; }

SupportClassifier LoadClassifierOrDefault(const std::string& path) {
  if (!path.empty()) return SupportClassifier::Load(path);
  const std::filesystem::path file = DefaultModelFile();
  if (!std::filesystem::exists(file)) {
    throw InputError(
        fmt::format("no support classifier at {} (the default); train one with `pilesafe train` and "
                    "name it with --model",
                    file.string()));
  }
  return SupportClassifier::Load(file);
}

Eigen::MatrixXd PredictSupport(const SupportClassifier& classifier, const std::vector<ConvexPolyhedron>& objects,
                               const std::vector<Eigen::Vector3f>& cloud_W, double floor_z) {
  const int n = static_cast<int>(objects.size());
  const auto descriptors = DescribeObjects(objects, cloud_W, floor_z, classifier.features());
  std::vector<PairFeatureVector> rows;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) rows.push_back(PairFeatures(descriptors[i], descriptors[j]));
  const std::vector<double> p = classifier.Predict(rows);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, n);
  size_t k = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) out(i, j) = p[k++];
  return out;
}

MovableSupport PredictMovableSupport(const SupportClassifier& classifier, const Bodies& bodies,
                                     const std::vector<Eigen::Vector3f>& cloud_W, double floor_z) {
  MovableSupport out;
  std::vector<ConvexPolyhedron> movable;
  for (int i = 0; i < bodies.size(); ++i) {
    if (bodies.is_static()[i]) continue;
    out.objects.push_back(i);
    movable.push_back(bodies.polyhedra()[i]);
  }
  out.probabilities = PredictSupport(classifier, movable, cloud_W, floor_z);
  return out;
}

IcsoDecision DecideIcso(const SupportClassifier& classifier, const Bodies& bodies, const std::vector<std::string>& ids,
                        const std::vector<Eigen::Vector3f>& cloud_W, double floor_z) {
  IcsoDecision out;
  MovableSupport support = PredictMovableSupport(classifier, bodies, cloud_W, floor_z);
  out.objects = std::move(support.objects);
  out.probabilities = std::move(support.probabilities);
  std::vector<double> heights;
  for (const auto& p : bodies.polyhedra()) heights.push_back(p.centroid().z());
  out.worlds = SummariseWorlds(out.probabilities);
  out.ranking = RankByWorlds(out.worlds, out.objects, heights, ids);
  return out;
}

}  // namespace pilesafe
