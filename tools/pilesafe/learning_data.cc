#include "tools/pilesafe/learning_data.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/sim/pile_generator.h"

namespace pilesafe::cli {

void WritePairFileHeader(std::ostream& out, const std::string& kind, const FeatureParameters& features,
                         const PairDatasetOptions& options, int objects) {
  out << fmt::format(
      "# pilesafe pairs: definition={} sigma={} offset={} cutoff={} kind={} objects={} detected={} "
      "subsets={}\n",
      kFeatureDefinition, features.sigma, features.offset, features.cutoff, kind, objects, options.detected,
      options.subsets);
  out << "pile,subset,x,y";
  for (const auto name : PairFeatureNames()) out << ',' << name;
  out << ",supports\n";
}

void WritePairRows(std::ostream& out, std::uint64_t pile_seed, const Scene& pile,
                   const std::vector<PileSample>& samples) {
  for (const auto& s : samples) {
    out << pile_seed << ',' << s.subset << ',' << pile.objects[s.x].id << ',' << pile.objects[s.y].id;
    for (float f : s.pair.features) out << ',' << fmt::format("{:.6g}", f);
    out << ',' << (s.pair.supports ? 1 : 0) << '\n';
  }
}

namespace {

std::string HeaderValue(const std::string& header, const std::string& key, const std::string& source) {
  const std::string pattern = " " + key + "=";
  const size_t at = header.find(pattern);
  if (at == std::string::npos) throw InputError(fmt::format("{}: line 1 has no {}=", source, key));
  const size_t start = at + pattern.size();
  return header.substr(start, header.find(' ', start) - start);
}

double ParseDouble(std::string_view text, const std::string& where) {
  double v = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (error != std::errc() || end != text.data() + text.size()) {
    throw InputError(fmt::format("{}: '{}' is not a number", where, text));
  }
  return v;
}

}  // namespace

PairFile ReadPairFile(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the pair file", source));
  std::string header, columns;
  std::getline(in, header);
  std::getline(in, columns);
  if (header.rfind("# pilesafe pairs:", 0) != 0) {
    throw InputError(
        fmt::format("{}: not a pair file of `pilesafe dataset` (line 1 should start '# pilesafe pairs:')", source));
  }
  const std::string definition = HeaderValue(header, "definition", source);
  if (definition != kFeatureDefinition) {
    throw InputError(fmt::format("{}: pairs of features '{}'; this pilesafe computes '{}': regenerate them", source,
                                 definition, kFeatureDefinition));
  }
  PairFile file;
  file.kind = HeaderValue(header, "kind", source);
  file.features = {ParseDouble(HeaderValue(header, "sigma", source), source + ": sigma"),
                   ParseDouble(HeaderValue(header, "offset", source), source + ": offset"),
                   ParseDouble(HeaderValue(header, "cutoff", source), source + ": cutoff")};
  constexpr int kColumns = 4 + kPairFeatureCount + 1;
  std::string line;
  for (int number = 3; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = fmt::format("{}:{}", source, number);
    std::vector<std::string_view> cells;
    std::string_view rest = line;
    for (size_t comma; (comma = rest.find(',')) != std::string_view::npos; rest.remove_prefix(comma + 1)) {
      cells.push_back(rest.substr(0, comma));
    }
    cells.push_back(rest);
    if (static_cast<int>(cells.size()) != kColumns) {
      throw InputError(fmt::format("{}: {} columns, expected {}", where, cells.size(), kColumns));
    }
    LabelledPair pair;
    for (int f = 0; f < kPairFeatureCount; ++f) pair.features[f] = static_cast<float>(ParseDouble(cells[4 + f], where));
    const double label = ParseDouble(cells.back(), where);
    if (label != 0.0 && label != 1.0) throw InputError(fmt::format("{}: supports must be 0 or 1", where));
    pair.supports = label == 1.0;
    file.pile.push_back(static_cast<std::uint64_t>(ParseDouble(cells[0], where)));
    file.pairs.push_back(pair);
  }
  return file;
}

ScannedPile GenerateScannedPile(const std::string& kind, int objects, std::uint64_t seed) {
  PileOptions options;
  options.kind = kind;
  options.objects = objects;
  options.seed = seed;
  ScannedPile out{GeneratePile(options).scene, {}};
  out.scan = SimulateScan(out.pile, SensorByName("kinect"), DefaultSensorPose(), seed);
  return out;
}

nlohmann::ordered_json ScoreJson(const BinaryScore& s) {
  return {{"pairs", s.total()},
          {"positives", s.tp + s.fn},
          {"success", s.success()},
          {"ber", s.ber()},
          {"tpr", s.tpr()},
          {"fpr", s.fpr()},
          {"confusion", {{"tp", s.tp}, {"fp", s.fp}, {"tn", s.tn}, {"fn", s.fn}}}};
}

int FoldOf(std::uint64_t pile_seed, int folds) {
  std::uint64_t h = pile_seed * 0x9E3779B97F4A7C15ull;
  h ^= h >> 29;
  return static_cast<int>(h % static_cast<std::uint64_t>(folds));
}

std::vector<LabelledPair> Subsample(std::vector<LabelledPair> pairs, int max, std::uint64_t seed) {
  if (max > 0 && static_cast<int>(pairs.size()) > max) {
    std::mt19937_64 rng(seed);
    std::shuffle(pairs.begin(), pairs.end(), rng);
    pairs.resize(max);
  }
  return pairs;
}

BinaryScore ScoreOn(const SupportClassifier& classifier, const std::vector<LabelledPair>& test) {
  std::vector<PairFeatureVector> rows;
  for (const auto& p : test) rows.push_back(p.features);
  const std::vector<double> p = classifier.Predict(rows);
  BinaryScore score;
  for (size_t i = 0; i < test.size(); ++i) score.Add(p[i], test[i].supports);
  return score;
}

BinaryScore CrossValidate(const PairFile& data, const TrainingOptions& options, int folds, int max_train) {
  BinaryScore total;
  for (int fold = 0; fold < folds; ++fold) {
    std::vector<LabelledPair> train, test;
    for (size_t i = 0; i < data.pairs.size(); ++i) {
      (FoldOf(data.pile[i], folds) == fold ? test : train).push_back(data.pairs[i]);
    }
    if (test.empty()) continue;
    const SupportClassifier model =
        SupportClassifier::Train(Subsample(std::move(train), max_train, options.seed + fold), data.features, options);
    total.Add(ScoreOn(model, test));
  }
  return total;
}

}  // namespace pilesafe::cli
