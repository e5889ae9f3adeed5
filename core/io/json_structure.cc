#include "core/io/json_structure.h"

#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"

namespace pilesafe {
namespace {

// SAX events of nlohmann::json: depth, and the keys seen in each open object.
class StructureCheck final : public nlohmann::json_sax<nlohmann::json> {
 public:
  StructureCheck(std::string_view source, int max_depth) : source_(source), max_depth_(max_depth) {}

  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override {
    Open();
    keys_.emplace_back();
    current_.emplace_back();
    return true;
  }
  bool key(string_t& key) override {
    if (!keys_.back().insert(key).second) {
      throw InputError(fmt::format("{}: key \"{}\" appears twice in {}", source_, key, Where(current_.size() - 1)));
    }
    current_.back() = key;
    return true;
  }
  bool end_object() override {
    keys_.pop_back();
    current_.pop_back();
    --depth_;
    return true;
  }
  bool start_array(std::size_t) override {
    Open();
    return true;
  }
  bool end_array() override {
    --depth_;
    return true;
  }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) override {
    std::string what = e.what();
    if (const auto at = what.find("] "); at != std::string::npos) what = what.substr(at + 2);
    throw InputError(fmt::format("{}: not valid JSON at byte {}: {}", source_, position, what));
  }

 private:
  void Open() {
    if (++depth_ > max_depth_) {
      throw InputError(fmt::format("{}: arrays and objects nested deeper than {} in {}", source_, max_depth_,
                                   Where(current_.size())));
    }
  }
  // The keys that lead to the object `levels` deep ("objects.shape"), array indices left out.
  std::string Where(std::size_t levels) const {
    if (levels == 0) return "the top-level object";
    std::string out;
    for (std::size_t i = 0; i < levels; ++i) out += (i ? "." : "") + current_[i];
    return "\"" + out + "\"";
  }

  std::string_view source_;
  int max_depth_;
  int depth_ = 0;
  std::vector<std::set<std::string>> keys_;
  std::vector<std::string> current_;  ///< the key last read in each open object
};

}  // namespace

void CheckJsonStructure(std::string_view json, std::string_view source, int max_depth) {
  StructureCheck check(source, max_depth);
  nlohmann::json::sax_parse(json.begin(), json.end(), &check);
}

}  // namespace pilesafe
