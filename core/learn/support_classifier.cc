#include "core/learn/support_classifier.h"

#include <libsvm/svm.h>
#include <unistd.h>
#include <xgboost/c_api.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"

namespace pilesafe {
namespace {

// ---- base64 (RFC 4648), for the binary classifier inside the JSON model file ----

constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string EncodeBase64(std::string_view bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (size_t k = 0; k < 3; ++k) v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (size_t k = 0; k < 4; ++k) out.push_back(k <= n ? kBase64[(v >> (18 - 6 * k)) & 63] : '=');
  }
  return out;
}

std::string DecodeBase64(std::string_view text, std::string_view source) {
  std::string out;
  std::uint32_t v = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    const char* at = std::char_traits<char>::find(kBase64, 64, c);
    if (at == nullptr) throw InputError(fmt::format("{}: the classifier payload is not base64", source));
    v = (v << 6) | static_cast<std::uint32_t>(at - kBase64);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((v >> bits) & 0xff));
    }
  }
  return out;
}

// ---- XGBoost ----

void CheckXgb(int code, std::string_view what) {
  if (code != 0) throw InputError(fmt::format("XGBoost: {}: {}", what, XGBGetLastError()));
}

struct XgbMatrix {
  DMatrixHandle handle = nullptr;
  explicit XgbMatrix(const std::vector<PairFeatureVector>& rows) {
    static_assert(sizeof(PairFeatureVector) == kPairFeatureCount * sizeof(float));
    CheckXgb(XGDMatrixCreateFromMat(rows.empty() ? nullptr : rows.front().data(), rows.size(), kPairFeatureCount,
                                    std::nanf(""), &handle),
             "creating a matrix");
  }
  ~XgbMatrix() { XGDMatrixFree(handle); }
  XgbMatrix(const XgbMatrix&) = delete;
  XgbMatrix& operator=(const XgbMatrix&) = delete;
};

struct XgbBooster {
  BoosterHandle handle = nullptr;
  XgbBooster(const DMatrixHandle* train, bst_ulong count) {
    CheckXgb(XGBoosterCreate(train, count, &handle), "creating a booster");
  }
  ~XgbBooster() { XGBoosterFree(handle); }
  XgbBooster(const XgbBooster&) = delete;
  XgbBooster& operator=(const XgbBooster&) = delete;
  void Set(const char* name, const std::string& value) const {
    CheckXgb(XGBoosterSetParam(handle, name, value.c_str()), fmt::format("parameter {}", name));
  }
};

// ---- LibSVM ----

void SilentSvm(const char*) {}

struct SvmModelDeleter {
  void operator()(svm_model* model) const { svm_free_and_destroy_model(&model); }
};
using SvmModel = std::unique_ptr<svm_model, SvmModelDeleter>;

// A temporary file, removed when it goes out of scope (LibSVM reads and writes models only
// through file names).
struct TempFile {
  std::string path;
  TempFile() {
    char name[] = "/tmp/pilesafe-svm-XXXXXX";
    const int fd = mkstemp(name);
    if (fd < 0) throw InputError("LibSVM: cannot create a temporary file in /tmp");
    close(fd);
    path = name;
  }
  ~TempFile() { std::remove(path.c_str()); }
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string SvmToText(const svm_model* model) {
  TempFile file;
  if (svm_save_model(file.path.c_str(), model) != 0) throw InputError("LibSVM: cannot write the model");
  return ReadAll(file.path);
}

SvmModel SvmFromText(const std::string& text, std::string_view source) {
  TempFile file;
  std::ofstream(file.path, std::ios::binary) << text;
  SvmModel model(svm_load_model(file.path.c_str()));
  if (!model) throw InputError(fmt::format("{}: the LibSVM model in it cannot be read", source));
  if (svm_check_probability_model(model.get()) == 0) {
    throw InputError(fmt::format("{}: the LibSVM model was trained without probability estimates", source));
  }
  return model;
}

}  // namespace

std::string_view ClassifierName(ClassifierKind kind) {
  switch (kind) {
    case ClassifierKind::kRandomForest: return "random_forest";
    case ClassifierKind::kBoostedTrees: return "boosted_trees";
    case ClassifierKind::kSvm: return "svm";
  }
  return "unknown";
}

ClassifierKind ClassifierByName(std::string_view name) {
  if (name == "random_forest" || name == "rf") return ClassifierKind::kRandomForest;
  if (name == "boosted_trees" || name == "gbt") return ClassifierKind::kBoostedTrees;
  if (name == "svm") return ClassifierKind::kSvm;
  throw InputError(fmt::format("unknown classifier '{}': use random_forest (rf), boosted_trees (gbt) or svm", name));
}

struct SupportClassifier::Impl {
  ClassifierKind kind = ClassifierKind::kRandomForest;
  FeatureParameters features;
  std::string description;
  std::string payload;                                    // XGBoost UBJSON bytes or LibSVM model text
  std::array<double, kPairFeatureCount> mean{}, scale{};  // SVM standardisation
  std::unique_ptr<XgbBooster> booster;
  SvmModel svm;

  // Rebuilds the live classifier from the payload.
  void Restore(std::string_view source) {
    if (kind == ClassifierKind::kSvm) {
      svm = SvmFromText(payload, source);
    } else {
      booster = std::make_unique<XgbBooster>(nullptr, 0);
      if (XGBoosterLoadModelFromBuffer(booster->handle, payload.data(), payload.size()) != 0) {
        throw InputError(fmt::format("{}: the XGBoost model in it cannot be read: {}", source, XGBGetLastError()));
      }
      booster->Set("nthread", "1");
    }
  }
};

SupportClassifier::SupportClassifier(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SupportClassifier::SupportClassifier(SupportClassifier&&) noexcept = default;
SupportClassifier& SupportClassifier::operator=(SupportClassifier&&) noexcept = default;
SupportClassifier::~SupportClassifier() = default;

ClassifierKind SupportClassifier::kind() const { return impl_->kind; }
const FeatureParameters& SupportClassifier::features() const { return impl_->features; }
const std::string& SupportClassifier::description() const { return impl_->description; }

SupportClassifier SupportClassifier::Train(const std::vector<LabelledPair>& pairs, const FeatureParameters& features,
                                           const TrainingOptions& options, std::string description) {
  size_t positives = 0;
  for (const auto& p : pairs) positives += p.supports ? 1 : 0;
  if (pairs.empty() || positives == 0 || positives == pairs.size()) {
    throw InputError(fmt::format("training needs pairs of both classes; got {} pairs, {} of them supporting",
                                 pairs.size(), positives));
  }
  auto impl = std::make_unique<Impl>();
  impl->kind = options.kind;
  impl->features = features;
  impl->description = std::move(description);
  if (options.kind == ClassifierKind::kSvm) {
    const double n = static_cast<double>(pairs.size());
    for (const auto& p : pairs)
      for (int f = 0; f < kPairFeatureCount; ++f) impl->mean[f] += p.features[f] / n;
    for (const auto& p : pairs)
      for (int f = 0; f < kPairFeatureCount; ++f) impl->scale[f] += std::pow(p.features[f] - impl->mean[f], 2) / n;
    for (double& s : impl->scale) s = s > 0.0 ? 1.0 / std::sqrt(s) : 1.0;
    std::vector<svm_node> nodes(pairs.size() * (kPairFeatureCount + 1));
    std::vector<svm_node*> rows(pairs.size());
    std::vector<double> labels(pairs.size());
    for (size_t i = 0; i < pairs.size(); ++i) {
      rows[i] = &nodes[i * (kPairFeatureCount + 1)];
      for (int f = 0; f < kPairFeatureCount; ++f) {
        rows[i][f] = {f + 1, (pairs[i].features[f] - impl->mean[f]) * impl->scale[f]};
      }
      rows[i][kPairFeatureCount] = {-1, 0.0};
      labels[i] = pairs[i].supports ? 1.0 : 0.0;
    }
    svm_problem problem{static_cast<int>(pairs.size()), labels.data(), rows.data()};
    svm_parameter param{};
    param.svm_type = C_SVC;
    param.kernel_type = RBF;
    param.gamma = options.svm_gamma > 0.0 ? options.svm_gamma : 1.0 / kPairFeatureCount;
    param.C = options.svm_c;
    param.cache_size = 500;
    param.eps = 1e-3;
    param.shrinking = 1;
    param.probability = 1;  // Platt scaling, fitted by LibSVM's internal 5-fold cross-validation
    if (const char* error = svm_check_parameter(&problem, &param)) throw InputError(fmt::format("LibSVM: {}", error));
    svm_set_print_string_function(&SilentSvm);
    std::srand(static_cast<unsigned>(options.seed));  // LibSVM's cross-validation folds use rand()
    // The trained model points into `nodes`; keep the text form and reload it standalone.
    SvmModel trained(svm_train(&problem, &param));
    impl->payload = SvmToText(trained.get());
  } else {
    std::vector<PairFeatureVector> rows;
    std::vector<float> labels;
    rows.reserve(pairs.size());
    for (const auto& p : pairs) {
      rows.push_back(p.features);
      labels.push_back(p.supports ? 1.0f : 0.0f);
    }
    XgbMatrix train(rows);
    CheckXgb(XGDMatrixSetFloatInfo(train.handle, "label", labels.data(), labels.size()), "setting labels");
    XgbBooster booster(&train.handle, 1);
    booster.Set("objective", "binary:logistic");
    booster.Set("tree_method", "hist");
    booster.Set("nthread", std::to_string(std::max(1, options.threads)));
    booster.Set("seed", std::to_string(options.seed));
    booster.Set("verbosity", "0");
    // Start from the prior, not from 0.5: a forest's single Newton step from 0.5 cannot leave
    // [0.12, 0.88], which would make every object look equally risky when supports are rare.
    booster.Set("base_score", fmt::format("{}", static_cast<double>(positives) / static_cast<double>(pairs.size())));
    int rounds = options.trees;
    if (options.kind == ClassifierKind::kRandomForest) {
      // One round of `trees` parallel trees on bootstrap-like row samples and random feature
      // subsets per split: a random forest (XGBoost's documented recipe).
      booster.Set("num_parallel_tree", std::to_string(options.trees));
      booster.Set("learning_rate", "1");
      booster.Set("subsample", "0.632");
      booster.Set("colsample_bynode", "0.3");
      booster.Set("max_depth", std::to_string(options.max_depth));
      booster.Set("min_child_weight", "2");
      booster.Set("reg_lambda", "1e-5");
      rounds = 1;
    } else {
      booster.Set("learning_rate", "0.1");
      booster.Set("max_depth", std::to_string(std::min(options.max_depth, 6)));
      booster.Set("subsample", "0.8");
    }
    for (int round = 0; round < rounds; ++round) {
      CheckXgb(XGBoosterUpdateOneIter(booster.handle, round, train.handle), "training");
    }
    bst_ulong length = 0;
    const char* bytes = nullptr;
    CheckXgb(XGBoosterSaveModelToBuffer(booster.handle, R"({"format": "ubj"})", &length, &bytes), "saving");
    impl->payload.assign(bytes, length);
  }
  impl->Restore("the trained model");
  return SupportClassifier(std::move(impl));
}

std::vector<double> SupportClassifier::Predict(const std::vector<PairFeatureVector>& features) const {
  std::vector<double> out;
  out.reserve(features.size());
  if (features.empty()) return out;
  if (impl_->kind == ClassifierKind::kSvm) {
    int labels[2];
    svm_get_labels(impl_->svm.get(), labels);
    const int positive = labels[0] == 1 ? 0 : 1;
    std::array<svm_node, kPairFeatureCount + 1> row;
    for (const auto& f : features) {
      for (int k = 0; k < kPairFeatureCount; ++k) row[k] = {k + 1, (f[k] - impl_->mean[k]) * impl_->scale[k]};
      row[kPairFeatureCount] = {-1, 0.0};
      double probability[2];
      svm_predict_probability(impl_->svm.get(), row.data(), probability);
      out.push_back(probability[positive]);
    }
    return out;
  }
  XgbMatrix matrix(features);
  bst_ulong length = 0;
  const float* result = nullptr;
  CheckXgb(XGBoosterPredict(impl_->booster->handle, matrix.handle, 0, 0, 0, &length, &result), "predicting");
  out.assign(result, result + length);
  return out;
}

void SupportClassifier::Save(const std::filesystem::path& path) const {
  nlohmann::ordered_json j = {
      {"format", kFormat},
      {"version", kVersion},
      {"features",
       {{"definition", kFeatureDefinition},
        {"count", kPairFeatureCount},
        {"sigma", impl_->features.sigma},
        {"offset", impl_->features.offset},
        {"cutoff", impl_->features.cutoff}}},
      {"classifier", ClassifierName(impl_->kind)},
      {"description", impl_->description},
  };
  if (impl_->kind == ClassifierKind::kSvm) j["standardise"] = {{"mean", impl_->mean}, {"inverse_std", impl_->scale}};
  j["payload"] = EncodeBase64(impl_->payload);
  std::ofstream out(path);
  out << j.dump(1) << "\n";
  if (!out) throw InputError(fmt::format("{}: cannot write the model file", path.string()));
}

SupportClassifier SupportClassifier::Load(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the model file", source));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    // The parser quotes what it last read, which can be most of a damaged file.
    const std::string what = e.what();
    throw InputError(
        fmt::format("{}: not a JSON model file: {}", source, what.size() > 300 ? what.substr(0, 300) + "…" : what));
  }
  try {
    if (!j.is_object() || j.value("format", "") != kFormat) {
      throw InputError(fmt::format("{}: not a pilesafe support model (format should be \"{}\")", source, kFormat));
    }
    if (j.at("version").get<int>() != kVersion) {
      throw InputError(fmt::format("{}: model file version {}, this pilesafe reads version {}", source,
                                   j.at("version").get<int>(), kVersion));
    }
    const auto& f = j.at("features");
    const std::string definition = f.at("definition").get<std::string>();
    const int count = f.at("count").get<int>();
    if (definition != kFeatureDefinition || count != kPairFeatureCount) {
      throw InputError(fmt::format(
          "{}: the model was trained on features '{}' ({} of them); this pilesafe computes '{}' ({}): retrain it "
          "with `pilesafe train`",
          source, definition, count, kFeatureDefinition, kPairFeatureCount));
    }
    auto impl = std::make_unique<Impl>();
    impl->features = {f.at("sigma").get<double>(), f.at("offset").get<double>(), f.at("cutoff").get<double>()};
    impl->kind = ClassifierByName(j.at("classifier").get<std::string>());
    impl->description = j.value("description", "");
    if (impl->kind == ClassifierKind::kSvm) {
      const auto mean = j.at("standardise").at("mean").get<std::vector<double>>();
      const auto scale = j.at("standardise").at("inverse_std").get<std::vector<double>>();
      if (mean.size() != kPairFeatureCount || scale.size() != kPairFeatureCount) {
        throw InputError(fmt::format("{}: standardise needs {} means and deviations", source, kPairFeatureCount));
      }
      std::copy(mean.begin(), mean.end(), impl->mean.begin());
      std::copy(scale.begin(), scale.end(), impl->scale.begin());
    }
    impl->payload = DecodeBase64(j.at("payload").get<std::string>(), source);
    impl->Restore(source);
    return SupportClassifier(std::move(impl));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: malformed model file: {}", source, e.what()));
  }
}

}  // namespace pilesafe
