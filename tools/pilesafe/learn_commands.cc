// pilesafe dataset and pilesafe train: the ICSO classifier's data and training.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "core/learn/support_dataset.h"
#include "core/sim/range_sensor.h"
#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/learning_data.h"
#include "tools/pilesafe/parallel_jobs.h"

namespace pilesafe::cli {

int RunDataset(const DatasetOptions& options) {
  if (options.output.empty()) throw InputError("dataset: -o FOLDER is required");
  if (options.piles < 1 || options.detected < 2 || options.subsets < 1) {
    throw InputError("dataset: --piles and --subsets must be at least 1, --detect at least 2");
  }
  const std::filesystem::path dir = options.output;
  std::filesystem::create_directories(dir);
  PairDatasetOptions pairs;
  pairs.detected = options.detected;
  pairs.subsets = options.subsets;
  pairs.features = {options.sigma, options.offset, options.cutoff};
  nlohmann::ordered_json report = {{"folder", dir.string()}, {"kinds", nlohmann::ordered_json::array()}};
  const auto start = std::chrono::steady_clock::now();
  const std::vector<int> units = ParseShard(options.shard, "dataset --shard").Of(options.piles);  // k of seed + k
  const int piles = static_cast<int>(units.size());
  for (const auto& kind : options.kinds) {
    std::vector<std::string> rows(piles);
    std::vector<long> positives(piles, 0), counts(piles, 0);
    const auto seed_of = [&](int k) {
      return options.seed + static_cast<unsigned long long>(units[static_cast<size_t>(k)]);
    };
    const auto failures = RunParallel(
        piles, options.jobs, [&](int k) { return fmt::format("{} pile seed {}", kind, seed_of(k)); },
        [&](int k) {
          const auto [pile, scan] = GenerateScannedPile(kind, options.objects, seed_of(k));
          const auto samples = LabelPile(pile, scan, DefaultSensorPose(), pairs, seed_of(k));
          std::ostringstream text;
          WritePairRows(text, seed_of(k), pile, samples);
          rows[k] = text.str();
          counts[k] = static_cast<long>(samples.size());
          for (const auto& s : samples) positives[k] += s.pair.supports ? 1 : 0;
        });
    const std::filesystem::path file = dir / (kind + ".csv");
    std::ofstream out(file);
    WritePairFileHeader(out, kind, pairs.features, pairs, options.objects);
    for (const auto& r : rows) out << r;
    if (!out) throw InputError(fmt::format("{}: cannot write", file.string()));
    long total = 0, supporting = 0;
    for (int k = 0; k < piles; ++k) {
      total += counts[k];
      supporting += positives[k];
    }
    report["kinds"].push_back({{"kind", kind},
                               {"file", file.string()},
                               {"piles", piles - static_cast<int>(failures.size())},
                               {"pairs", total},
                               {"supporting", supporting},
                               {"skipped", failures}});
    if (!options.json) {
      fmt::print("{}: {} pairs ({} supporting, {:.1f} %) from {} piles of {} {} objects; {} piles skipped\n",
                 file.string(), total, supporting, total ? 100.0 * supporting / total : 0.0, piles - failures.size(),
                 options.objects, kind, failures.size());
      for (const auto& f : failures) fmt::print("  skipped {}\n", f);
    }
  }
  report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ofstream(dir / "dataset.json") << report.dump(2) << "\n";
  if (options.json) std::cout << report.dump(2) << "\n";
  return 0;
}

int RunTrain(const TrainOptions& options) {
  if (options.inputs.empty()) throw InputError("train: name at least one pair file");
  if (options.output.empty()) throw InputError("train: -o MODEL is required");
  PairFile data;
  std::vector<std::string> kinds;
  for (const auto& input : options.inputs) {
    PairFile file = ReadPairFile(input);
    if (!kinds.empty() && !(file.features == data.features)) {
      throw InputError(fmt::format("{}: made with other feature parameters than {}", input, options.inputs.front()));
    }
    data.features = file.features;
    kinds.push_back(file.kind);
    data.pile.insert(data.pile.end(), file.pile.begin(), file.pile.end());
    data.pairs.insert(data.pairs.end(), file.pairs.begin(), file.pairs.end());
  }
  TrainingOptions training;
  training.kind = ClassifierByName(options.classifier);
  training.trees = options.trees;
  training.max_depth = options.max_depth;
  training.seed = options.seed;
  const int max_train = options.max_train >= 0 ? options.max_train : (training.kind == ClassifierKind::kSvm ? 8000 : 0);
  const auto start = std::chrono::steady_clock::now();
  nlohmann::ordered_json report = {{"classifier", ClassifierName(training.kind)},
                                   {"kinds", kinds},
                                   {"pairs", data.pairs.size()},
                                   {"max_train", max_train}};
  if (options.folds >= 2) {
    const BinaryScore cv = CrossValidate(data, training, options.folds, max_train);
    report["cross_validation"] = ScoreJson(cv);
    report["cross_validation"]["folds"] = options.folds;
  }
  if (options.learning_curve) {
    // Fold 0 of 5 held out; growing random subsets of the other folds.
    std::vector<LabelledPair> train, test;
    for (size_t i = 0; i < data.pairs.size(); ++i)
      (FoldOf(data.pile[i], 5) == 0 ? test : train).push_back(data.pairs[i]);
    report["learning_curve"] = nlohmann::ordered_json::array();
    std::vector<int> sizes;
    const int most = max_train > 0 ? std::min<int>(max_train, train.size()) : static_cast<int>(train.size());
    for (int size = 250; size < most; size *= 2) sizes.push_back(size);
    sizes.push_back(most);
    for (int size : sizes) {
      const SupportClassifier model =
          SupportClassifier::Train(Subsample(train, size, options.seed), data.features, training);
      const BinaryScore score = ScoreOn(model, test);
      report["learning_curve"].push_back({{"train_pairs", size}, {"success", score.success()}, {"ber", score.ber()}});
      if (!options.json)
        fmt::print(stderr, "learning curve: {} pairs, success {:.3f}, BER {:.3f}\n", size, score.success(),
                   score.ber());
    }
  }
  const std::vector<LabelledPair> final_pairs = Subsample(data.pairs, max_train, options.seed);
  const std::string settings =
      training.kind == ClassifierKind::kSvm
          ? fmt::format("RBF, C {}, gamma 1/{}", training.svm_c, kPairFeatureCount)
          : fmt::format(
                "{} trees, depth {}", training.trees,
                training.kind == ClassifierKind::kBoostedTrees ? std::min(training.max_depth, 6) : training.max_depth);
  const std::string description =
      fmt::format("{} trained on {} pairs of {} ({}, seed {})", ClassifierName(training.kind), final_pairs.size(),
                  fmt::join(kinds, "+"), settings, options.seed);
  const SupportClassifier model = SupportClassifier::Train(final_pairs, data.features, training, description);
  model.Save(options.output);
  report["model"] = options.output;
  report["model_bytes"] = std::filesystem::file_size(options.output);
  report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.json) {
    std::cout << report.dump(2) << "\n";
    return 0;
  }
  fmt::print("{}: {}\n", options.output, description);
  if (report.contains("cross_validation")) {
    const auto& cv = report["cross_validation"];
    fmt::print("  {}-fold cross-validation (grouped by pile): success {:.3f}, BER {:.3f}, TPR {:.3f}, FPR {:.3f}\n",
               options.folds, cv["success"].get<double>(), cv["ber"].get<double>(), cv["tpr"].get<double>(),
               cv["fpr"].get<double>());
  }
  fmt::print("  {:.1f} s\n", report["seconds"].get<double>());
  return 0;
}

Command DatasetCommand() {
  auto o = std::make_shared<DatasetOptions>();
  o->jobs = DefaultJobs();
  return {
      "dataset",
      "Labelled pairs for the ICSO support classifier: generated piles, a simulated Kinect scan each, incomplete "
      "detections from the visible layer, labels from the CSO cascade of the complete pile. Writes KIND.csv per "
      "kind.",
      [o](Arguments& args) {
        args.Add({.names = "--kinds", .target = &o->kinds, .help = "Kinds of pile", .check = {.choices = kPileKinds}});
        args.Add({.names = "--piles", .target = &o->piles, .help = "Piles per kind", .check = {.positive = true}});
        args.Add(
            {.names = "--objects", .target = &o->objects, .help = "Objects per pile", .check = {.min = 2, .max = 100}});
        args.Add({.names = "--detect",
                  .target = &o->detected,
                  .help = "Objects per incomplete detection (m)",
                  .check = {.min = 2, .max = 10}});
        args.Add({.names = "--subsets",
                  .target = &o->subsets,
                  .help = "Detections drawn per pile",
                  .check = {.positive = true}});
        args.Add({.names = "--seed", .target = &o->seed, .help = "First pile seed"});
        args.Add({.names = "--jobs", .target = &o->jobs, .help = "Threads", .check = {.min = 1, .max = 64}});
        args.Add({.names = "--shard",
                  .target = &o->shard,
                  .help = "I/N: only the piles k (seed SEED+k) with k mod N = I, of every kind; train takes the "
                          "shards' pair files together"});
        args.Add({.names = "--sigma", .target = &o->sigma, .help = "σ of the activation kernel, metres"});
        args.Add({.names = "--offset", .target = &o->offset, .help = "d: probe distance from the centroid, metres"});
        args.Add({.names = "--cutoff", .target = &o->cutoff, .help = "Kernel truncated beyond this many σ"});
        args.Add({.names = "-o,--output", .target = &o->output, .help = "Folder to write", .required = true});
        args.Flag("--json", &o->json, kJsonHelp);
      },
      [o] { return RunDataset(*o); }};
}

Command TrainCommand() {
  auto o = std::make_shared<TrainOptions>();
  return {"train", "Train a support classifier on pair files, cross-validate it by pile, and write the model file.",
          [o](Arguments& args) {
            args.Add({.names = "pairs",
                      .target = &o->inputs,
                      .help = "Pair files of `pilesafe dataset`",
                      .required = true,
                      .check = {.existing_file = true}});
            args.Add({.names = "--classifier",
                      .target = &o->classifier,
                      .help = "random_forest (rf), boosted_trees (gbt) or svm",
                      .check = {.choices = {"random_forest", "rf", "boosted_trees", "gbt", "svm"}}});
            args.Add({.names = "--trees",
                      .target = &o->trees,
                      .help = "Trees of the forest, or boosting rounds",
                      .check = {.min = 1, .max = 5000}});
            args.Add({.names = "--max-depth",
                      .target = &o->max_depth,
                      .help = "Depth of the trees",
                      .check = {.min = 1, .max = 30}});
            args.Add({.names = "--folds",
                      .target = &o->folds,
                      .help = "Cross-validation folds; 0 or 1 for none",
                      .check = {.min = 0, .max = 20}});
            args.Add({.names = "--max-train",
                      .target = &o->max_train,
                      .help = "Pairs to train on, subsampled; default all (8000 for svm)"});
            args.Flag("--learning-curve", &o->learning_curve, "Also measure success against training size");
            args.Add({.names = "--seed", .target = &o->seed, .help = "Seed of subsampling and training"});
            args.Add({.names = "-o,--output", .target = &o->output, .help = "Model file to write", .required = true});
            args.Flag("--json", &o->json, kJsonHelp);
          },
          [o] { return RunTrain(*o); }};
}

}  // namespace pilesafe::cli
