// The ICSO decision's two costly parts, each with a reference measured in the same run:
//  - possible worlds: exact enumeration for N = 3…7 detected objects, and the importance-
//    sampling estimate (100,000 samples) for N = 7 and 10; reference: brute force over all
//    2^(N(N−1)) assignments, which is only possible up to N = 4;
//  - features: the activation (DBAF) of 5 objects' 30 probe points on a Kinect-sized cloud
//    (640 × 480 points) through the probe grid, against the untruncated sum over every point.
//
//   build/release/tests/bench/icso_bench
#include <algorithm>
#include <cmath>
#include <random>

#include <benchmark/benchmark.h>

#include "core/decide/possible_worlds.h"
#include "core/geometry/shape.h"
#include "core/learn/pair_features.h"

namespace pilesafe {
namespace {

Eigen::MatrixXd Probabilities(int n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 0.3);  // supports are rare, as in generated piles
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) p(i, j) = u(rng);
  return p;
}

void BM_ExactWorlds(benchmark::State& state) {
  const Eigen::MatrixXd p = Probabilities(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(EnumerateWorlds(p));
}
BENCHMARK(BM_ExactWorlds)->DenseRange(3, 7)->Unit(benchmark::kMillisecond);

void BM_EstimatedWorlds(benchmark::State& state) {
  const Eigen::MatrixXd p = Probabilities(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(EstimateWorlds(p, 100000, 1));
}
BENCHMARK(BM_EstimatedWorlds)->Arg(7)->Arg(10)->Unit(benchmark::kMillisecond);

// Reference: every assignment, filtered by transitivity.
void BM_BruteForceWorlds(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::MatrixXd p = Probabilities(n);
  for (auto _ : state) {
    const int vars = n * (n - 1);
    double total = 0.0;
    for (std::uint64_t mask = 0; mask < (1ull << vars); ++mask) {
      Eigen::MatrixXi s = Eigen::MatrixXi::Zero(n, n);
      double w = 1.0;
      int b = 0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          if (i != j) {
            s(i, j) = (mask >> b++) & 1;
            w *= s(i, j) ? p(i, j) : 1.0 - p(i, j);
          }
      bool ok = true;
      for (int i = 0; i < n && ok; ++i)
        for (int j = 0; j < n && ok; ++j)
          for (int k = 0; k < n && ok; ++k)
            if (i != j && j != k && i != k && s(i, j) && s(j, k) && !s(i, k)) ok = false;
      if (ok) total += w;
    }
    benchmark::DoNotOptimize(total);
  }
}
BENCHMARK(BM_BruteForceWorlds)->DenseRange(3, 4)->Unit(benchmark::kMillisecond);

// Not a timing: how often each approximation for N = 7 picks the object the exact
// enumeration picks, on 10 classifiers like the trained ones (p uniform in [0, 0.3]), and the
// largest error of the estimate's expected costs. Reported as counters.
void BM_ApproximationsAgainstExactAtSeven(benchmark::State& state) {
  int agree_highest = 0, agree_sampled = 0;
  double worst_sampled = 0.0;
  constexpr int kTrials = 10;
  for (auto _ : state) {
    agree_highest = agree_sampled = 0;
    worst_sampled = 0.0;
    for (int t = 0; t < kTrials; ++t) {
      std::mt19937_64 rng(500 + t);
      std::uniform_real_distribution<double> u(0.0, 0.3);
      Eigen::MatrixXd p = Eigen::MatrixXd::Zero(7, 7);
      std::vector<double> heights(7);
      for (int i = 0; i < 7; ++i) {
        heights[i] = u(rng);
        for (int j = 0; j < 7; ++j)
          if (i != j) p(i, j) = u(rng);
      }
      const auto best = [](const std::vector<double>& c) { return std::min_element(c.begin(), c.end()) - c.begin(); };
      const WorldSummary exact = EnumerateWorlds(p);
      const WorldSummary sampled = EstimateWorlds(p, 100000, t + 1);
      agree_highest += best(exact.expected_cost) == best(SummariseHighestWorlds(p, heights, 6).expected_cost);
      agree_sampled += best(exact.expected_cost) == best(sampled.expected_cost);
      for (int k = 0; k < 7; ++k) {
        worst_sampled = std::max(worst_sampled, std::abs(sampled.expected_cost[k] - exact.expected_cost[k]));
      }
    }
  }
  state.counters["agree_highest6"] = agree_highest;
  state.counters["agree_sampled"] = agree_sampled;
  state.counters["worst_cost_error_sampled"] = worst_sampled;
}
BENCHMARK(BM_ApproximationsAgainstExactAtSeven)->Iterations(1)->Unit(benchmark::kSecond);

struct Cloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<ConvexPolyhedron> objects;
  Cloud() {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> x(-2.5f, 0.0f), y(-1.2f, 1.2f), z(0.0f, 2.0f);
    points.resize(640 * 480);
    for (auto& p : points) p = {x(rng), y(rng), z(rng)};
    for (int o = 0; o < 5; ++o) {
      Pose X_WB;
      X_WB.p_WB = {-0.4 * o, 0.1 * o, 0.3};
      objects.push_back(ConvexPolyhedron::FromShape(Box{{0.4, 0.4, 0.4}}, X_WB));
    }
  }
};
const Cloud& TheCloud() {
  static const Cloud cloud;
  return cloud;
}

void BM_ActivationProbeGrid(benchmark::State& state) {
  const Cloud& c = TheCloud();
  for (auto _ : state) benchmark::DoNotOptimize(DescribeObjects(c.objects, c.points, 0.0, {}));
}
BENCHMARK(BM_ActivationProbeGrid)->Unit(benchmark::kMillisecond);

void BM_ActivationUntruncated(benchmark::State& state) {
  const Cloud& c = TheCloud();
  const FeatureParameters f;
  for (auto _ : state) {
    double total = 0.0;
    for (const auto& o : c.objects) {
      for (int k = 0; k < 6; ++k) {
        Eigen::Vector3d probe = o.centroid();
        probe[k / 2] += (k % 2 == 0 ? 1.0 : -1.0) * f.offset;
        for (const auto& q : c.points)
          total += std::exp(-(probe - q.cast<double>()).squaredNorm() / (2 * f.sigma * f.sigma));
      }
    }
    benchmark::DoNotOptimize(total);
  }
}
BENCHMARK(BM_ActivationUntruncated)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pilesafe

BENCHMARK_MAIN();
