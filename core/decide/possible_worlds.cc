#include "core/decide/possible_worlds.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace pilesafe {
namespace {

// The variables s(i, j), ordered by object: when object k is added, its variables with every
// earlier object, s(i, k) and s(k, i) for i < k, come next. Every triple is then checked as
// soon as the object with the highest index of the three has all its variables set.
struct Variables {
  int n = 0;
  std::vector<std::pair<int, int>> order;  // (i, j) per variable
  Eigen::MatrixXi index;                   // variable of (i, j), −1 on the diagonal
  // Per variable v: triples (a, b, c) of variable indices meaning s_a ∧ s_b ⇒ s_c, all three
  // set once v is; checked right after v is set.
  std::vector<std::vector<std::array<int, 3>>> checks;

  explicit Variables(int count) : n(count), index(Eigen::MatrixXi::Constant(count, count, -1)) {
    for (int k = 1; k < n; ++k) {
      for (int i = 0; i < k; ++i) {
        index(i, k) = static_cast<int>(order.size());
        order.emplace_back(i, k);
        index(k, i) = static_cast<int>(order.size());
        order.emplace_back(k, i);
      }
    }
    checks.resize(order.size());
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        for (int k = 0; k < n; ++k) {
          if (i == j || j == k || i == k) continue;
          const std::array<int, 3> t = {index(i, j), index(j, k), index(i, k)};
          checks[*std::max_element(t.begin(), t.end())].push_back(t);
        }
      }
    }
  }
  int size() const { return static_cast<int>(order.size()); }
};

void CheckProbabilities(const Eigen::MatrixXd& p) {
  if (p.rows() != p.cols()) throw std::invalid_argument("possible worlds: the probability matrix is not square");
  for (int i = 0; i < p.rows(); ++i) {
    for (int j = 0; j < p.cols(); ++j) {
      if (i != j && !std::isfinite(p(i, j))) {
        throw std::invalid_argument("possible worlds: probability of SUPP(" + std::to_string(i) + ", " +
                                    std::to_string(j) + ") is not finite");
      }
    }
  }
}

// Clamped probabilities in variable order.
std::vector<double> VariableProbabilities(const Variables& vars, const Eigen::MatrixXd& p) {
  std::vector<double> out;
  out.reserve(vars.order.size());
  for (const auto& [i, j] : vars.order) out.push_back(std::clamp(p(i, j), kMinProbability, 1.0 - kMinProbability));
  return out;
}

// Accumulates weighted worlds into marginals and p_safe.
struct Accumulator {
  const Variables& vars;
  double total = 0.0;
  std::vector<double> ones;  // weight of worlds with variable v = 1
  std::vector<double> safe;  // weight of worlds in which object k supports nothing
  std::int64_t worlds = 0;
  std::vector<char> supports;  // scratch: per object, whether it supports anything in this world

  explicit Accumulator(const Variables& v) : vars(v), ones(v.order.size(), 0.0), safe(v.n, 0.0), supports(v.n, 0) {}

  void Add(const std::vector<char>& value, double weight) {
    ++worlds;
    if (weight <= 0.0) return;
    total += weight;
    std::fill(supports.begin(), supports.end(), 0);
    for (int v = 0; v < vars.size(); ++v) {
      if (!value[v]) continue;
      ones[v] += weight;
      supports[vars.order[v].first] = 1;
    }
    for (int k = 0; k < vars.n; ++k) {
      if (!supports[k]) safe[k] += weight;
    }
  }

  WorldSummary Summary(bool exact) const {
    WorldSummary out;
    out.exact = exact;
    out.worlds = worlds;
    const int n = vars.n;
    out.marginal = Eigen::MatrixXd::Zero(n, n);
    out.expected_cost.assign(n, 0.0);
    out.p_safe.assign(n, n == 1 ? 1.0 : 0.0);
    if (total <= 0.0) return out;  // only when every sample failed: callers see p_safe 0
    for (int v = 0; v < vars.size(); ++v) {
      const auto [i, j] = vars.order[v];
      out.marginal(i, j) = ones[v] / total;
      out.expected_cost[i] += out.marginal(i, j);
    }
    for (int k = 0; k < n; ++k) out.p_safe[k] = safe[k] / total;
    return out;
  }
};

bool Violates(const std::array<int, 3>& t, const std::vector<char>& value) {
  return value[t[0]] && value[t[1]] && !value[t[2]];
}

// Depth-first over the variables; `visit(value, weight)` for each consistent world.
template <typename Visit>
void Enumerate(const Variables& vars, const std::vector<double>& prob, Visit&& visit) {
  const int count = vars.size();
  std::vector<char> value(count, 0);
  std::vector<double> weight(count + 1, 1.0);  // weight of the prefix before variable v
  // Iterative: state[v] = 0 (try 0 next), 1 (try 1 next), 2 (exhausted).
  std::vector<char> state(count + 1, 0);
  int v = 0;
  while (v >= 0) {
    if (v == count) {
      visit(value, weight[count]);
      --v;
      continue;
    }
    if (state[v] == 2) {
      state[v] = 0;
      --v;
      continue;
    }
    value[v] = state[v]++;
    const bool ok =
        std::none_of(vars.checks[v].begin(), vars.checks[v].end(), [&](const auto& t) { return Violates(t, value); });
    if (!ok) continue;
    weight[v + 1] = weight[v] * (value[v] ? prob[v] : 1.0 - prob[v]);
    ++v;
  }
}

constexpr int kMaxEnumerated = 7;

}  // namespace

WorldSummary EnumerateWorlds(const Eigen::MatrixXd& p) {
  CheckProbabilities(p);
  const int n = static_cast<int>(p.rows());
  if (n > kMaxEnumerated) {
    throw std::invalid_argument("possible worlds: exact enumeration is for at most 7 objects, not " +
                                std::to_string(n));
  }
  const Variables vars(n);
  Accumulator acc(vars);
  Enumerate(vars, VariableProbabilities(vars, p), [&](const std::vector<char>& value, double w) { acc.Add(value, w); });
  return acc.Summary(/*exact=*/true);
}

std::int64_t CountConsistentWorlds(int n) {
  if (n < 0 || n > kMaxEnumerated) throw std::invalid_argument("possible worlds: counts are for 0 to 7 objects");
  const Variables vars(n);
  std::int64_t count = 0;
  Enumerate(vars, std::vector<double>(vars.order.size(), 0.5), [&](const std::vector<char>&, double) { ++count; });
  return count;
}

WorldSummary EstimateWorlds(const Eigen::MatrixXd& p, int samples, std::uint64_t seed, const Deadline& deadline) {
  CheckProbabilities(p);
  if (samples < 1) throw std::invalid_argument("possible worlds: at least one sample is needed");
  const Variables vars(static_cast<int>(p.rows()));
  const std::vector<double> prob = VariableProbabilities(vars, p);
  Accumulator acc(vars);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<char> value(vars.order.size(), 0);
  for (int s = 0; s < samples; ++s) {
    if (deadline && s >= kMinSamplesBeforeDeadline && s % 16 == 0 && std::chrono::steady_clock::now() > *deadline) {
      break;
    }
    double weight = 1.0;
    for (int v = 0; v < vars.size() && weight > 0.0; ++v) {
      // Which values no triple closed by v forbids.
      bool allowed[2];
      for (char x = 0; x < 2; ++x) {
        value[v] = x;
        allowed[static_cast<unsigned char>(x)] = std::none_of(vars.checks[v].begin(), vars.checks[v].end(),
                                                              [&](const auto& t) { return Violates(t, value); });
      }
      if (allowed[0] && allowed[1]) {
        value[v] = uniform(rng) < prob[v] ? 1 : 0;
      } else if (allowed[0] || allowed[1]) {
        value[v] = allowed[1] ? 1 : 0;
        weight *= allowed[1] ? prob[v] : 1.0 - prob[v];
      } else {
        weight = 0.0;  // a dead end: this prefix has no consistent completion
      }
    }
    acc.Add(value, weight);
  }
  return acc.Summary(/*exact=*/false);
}

WorldSummary SummariseHighestWorlds(const Eigen::MatrixXd& p, const std::vector<double>& heights, int k) {
  CheckProbabilities(p);
  const int n = static_cast<int>(p.rows());
  if (static_cast<int>(heights.size()) != n) throw std::invalid_argument("possible worlds: one height per object");
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return heights[a] > heights[b]; });
  order.resize(std::min(n, std::max(k, 0)));
  const int m = static_cast<int>(order.size());
  Eigen::MatrixXd sub(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) sub(i, j) = p(order[i], order[j]);
  const WorldSummary top = EnumerateWorlds(sub);
  WorldSummary out;
  out.exact = false;
  out.worlds = top.worlds;
  out.marginal = Eigen::MatrixXd::Zero(n, n);
  out.expected_cost.assign(n, std::numeric_limits<double>::infinity());
  out.p_safe.assign(n, 0.0);
  for (int i = 0; i < m; ++i) {
    out.expected_cost[order[i]] = top.expected_cost[i];
    out.p_safe[order[i]] = top.p_safe[i];
    for (int j = 0; j < m; ++j) out.marginal(order[i], order[j]) = top.marginal(i, j);
  }
  return out;
}

WorldSummary SummariseWorlds(const Eigen::MatrixXd& p, int samples, std::uint64_t seed, const Deadline& deadline) {
  return p.rows() <= kMaxExactObjects ? EnumerateWorlds(p) : EstimateWorlds(p, samples, seed, deadline);
}

}  // namespace pilesafe
