// Runs the real `pilesafe` binary as a user would: exit codes, JSON on stdout, errors on stderr.
#include <sys/wait.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/io/scene_io.h"

namespace {

const std::filesystem::path kBinary = PILESAFE_CLI;
const std::filesystem::path kData = PILESAFE_TEST_DATA_DIR;

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

RunResult Pilesafe(const std::string& args) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto out = dir / ("pilesafe_cli_test_" + std::to_string(::getpid()) + ".out");
  const auto err = dir / ("pilesafe_cli_test_" + std::to_string(::getpid()) + ".err");
  const std::string command = kBinary.string() + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(command.c_str());
  RunResult run{WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out), Slurp(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return run;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(CliTest, OverlapsJsonListsThePenetratingPairs) {
  const RunResult run = Pilesafe("overlaps --json " + (kData / "overlapping_boxes.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  ASSERT_EQ(json["pairs"].size(), 3u) << run.out;
  const auto& floor_a = json["pairs"][0];
  EXPECT_EQ(floor_a["a"], "floor");
  EXPECT_EQ(floor_a["b"], "A");
  EXPECT_NEAR(floor_a["depth"].get<double>(), 0.02, 1e-12) << "A sinks 2 cm into the floor";
  EXPECT_NEAR(floor_a["mtv"][2].get<double>(), -0.02, 1e-12) << "mtv moves the floor (a) down, out of A";
  EXPECT_EQ(json["pairs"][1]["b"], "B");
  const auto& a_c = json["pairs"][2];
  EXPECT_EQ(a_c["b"], "C");
  EXPECT_NEAR(a_c["depth"].get<double>(), 0.01, 1e-12);
  EXPECT_NEAR(a_c["mtv"][2].get<double>(), -0.01, 1e-12) << "mtv moves A down, out of C";
  for (const auto& pair : json["pairs"]) {
    const double depth = pair["depth"];
    const double length =
        std::hypot(pair["mtv"][0].get<double>(), pair["mtv"][1].get<double>(), pair["mtv"][2].get<double>());
    EXPECT_NEAR(length, depth, 1e-12);
  }
}

TEST(CliTest, ConsistentSceneHasNoPairsAndTextSaysSo) {
  const RunResult json = Pilesafe("overlaps --json " + (kData / "stack_of_three.json").string());
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_TRUE(nlohmann::json::parse(json.out)["pairs"].empty()) << "touching is not overlapping";
  const RunResult text = Pilesafe("overlaps " + (kData / "overlapping_boxes.json").string());
  ASSERT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("3 overlapping pairs"), std::string::npos) << text.out;
}

TEST(CliTest, ToleranceFiltersShallowPairs) {
  const RunResult run = Pilesafe("overlaps --json --tolerance 0.015 " + (kData / "overlapping_boxes.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["pairs"].size(), 2u) << "the 1 cm pair is below 1.5 cm";
}

TEST(CliTest, BadInputExitsWithTwoAndNamesTheProblem) {
  const std::string bad = WriteTemp("pilesafe_bad_scene.json",
                                    R"({"objects": [{"id": "B3", "shape": {"box": {"size": [0.6, 0, 0.3]}},
                                        "pose": {"position": [0, 0, 0], "orientation": [1, 0, 0, 0]}}]})");
  RunResult run = Pilesafe("overlaps " + bad);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(bad), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("\"B3\""), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("non-positive"), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty());

  run = Pilesafe("overlaps /nonexistent.json");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("/nonexistent.json"), std::string::npos) << run.err;

  EXPECT_EQ(Pilesafe("").exit_code, 2) << "a subcommand is required";
  EXPECT_EQ(Pilesafe("overlaps").exit_code, 2) << "the scene is required";
  EXPECT_EQ(Pilesafe("overlaps --bogus x.json").exit_code, 2);
  EXPECT_EQ(Pilesafe("overlaps --tolerance -1 " + (kData / "stack_of_three.json").string()).exit_code, 2);
}

TEST(CliTest, SupportJsonHasContactsActAndSupp) {
  const RunResult run = Pilesafe("support --json " + (kData / "plank_on_tall_box.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  ASSERT_EQ(json["contacts"].size(), 3u);
  for (const auto& c : json["contacts"]) {
    EXPECT_TRUE(c["type"] == "polygon" || c["type"] == "segment" || c["type"] == "point");
    EXPECT_EQ(c["normal"].size(), 3u);
  }
  EXPECT_EQ(json["supp"], nlohmann::json::parse(R"([["tall", "plank"]])"));
  EXPECT_EQ(json["act"].size(), 2u);
  EXPECT_TRUE(json["time_ms"].is_number());
}

TEST(CliTest, DecideRanksSafestFirst) {
  const RunResult run = Pilesafe("decide --json " + (kData / "stack_of_three.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["mode"], "cso");
  EXPECT_EQ(json["safe"], true);
  ASSERT_EQ(json["ranking"].size(), 3u);
  EXPECT_EQ(json["ranking"][0]["id"], "top");
  EXPECT_EQ(json["ranking"][0]["p_safe"], 1.0);
  EXPECT_EQ(json["ranking"][2]["id"], "bottom");
  EXPECT_EQ(json["ranking"][2]["would_move"], nlohmann::json::parse(R"(["middle", "top"])"));

  const RunResult none = Pilesafe("decide " + (kData / "two_planks_leaning.json").string());
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_NE(none.out.find("NO object"), std::string::npos) << none.out;
  EXPECT_NE(none.out.find("remove A while holding B"), std::string::npos) << none.out;
}

TEST(CliTest, InconsistentAndIncompleteScenesAreRefusedByName) {
  // An object that cannot rest is not a refusal: it is unexplained, and never safe.
  RunResult run = Pilesafe("decide " + (kData / "cannot_rest.json").string());
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("unexplained (held by something unseen, never safe): box"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("NO object is safe"), std::string::npos) << run.out;
  run = Pilesafe("support " + (kData / "overlapping_boxes.json").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("penetrates"), std::string::npos) << run.err;
  const std::string incomplete = WriteTemp("pilesafe_incomplete.json", R"({"complete": false, "objects": [
      {"id": "A", "shape": {"box": {"size": [1, 1, 1]}}, "pose": {"position": [0, 0, 0.5], "orientation": [1, 0, 0, 0]}}]})");
  run = Pilesafe("decide " + incomplete);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("names no point cloud"), std::string::npos) << run.err;
}

TEST(CliTest, GenerateThenOracleAndDecide) {
  const std::string pile = (std::filesystem::temp_directory_path() / "pilesafe_cli_pile.json").string();
  const RunResult generated = Pilesafe("generate --kind box --objects 4 --seed 3 --json -o " + pile);
  ASSERT_EQ(generated.exit_code, 0) << generated.err;
  const auto summary = nlohmann::json::parse(generated.out);
  EXPECT_EQ(summary["objects"], 4);
  EXPECT_LT(summary["max_penetration"].get<double>(), 0.001);
  const RunResult oracle = Pilesafe("oracle --json --seconds 0.5 " + pile);
  ASSERT_EQ(oracle.exit_code, 0) << oracle.err;
  EXPECT_EQ(nlohmann::json::parse(oracle.out)["removals"].size(), 4u);
  EXPECT_EQ(nlohmann::json::parse(oracle.out)["seconds"], 0.5);
  EXPECT_EQ(Pilesafe("oracle --seconds 0 " + pile).exit_code, 2);
  const RunResult decide = Pilesafe("decide --json " + pile);
  ASSERT_EQ(decide.exit_code, 0) << decide.err;
  EXPECT_EQ(nlohmann::json::parse(decide.out)["ranking"].size(), 4u);
  EXPECT_EQ(Pilesafe("generate --kind tyre --objects 4 -o " + pile).exit_code, 2);
  EXPECT_EQ(Pilesafe("generate --objects 4 --noise-t -0.1 -o " + pile).exit_code, 2);
  const RunResult noisy =
      Pilesafe("generate --kind box --objects 4 --seed 3 --noise-t 0.05 --noise-r-deg 5 -o " + pile);
  ASSERT_EQ(noisy.exit_code, 0) << noisy.err;
  const RunResult translated = Pilesafe("refine --translations --json " + pile);
  ASSERT_EQ(translated.exit_code, 0) << translated.err;
  EXPECT_GT(nlohmann::json::parse(translated.out)["initial_total_dop"].get<double>(), 0.0) << "noise makes overlaps";
  // By default the covariances the noise wrote make it a settle, every object within its bound or named.
  const RunResult settled = Pilesafe("refine --json " + pile);
  ASSERT_EQ(settled.exit_code, 0) << settled.err;
  const auto report = nlohmann::json::parse(settled.out);
  EXPECT_EQ(report["algorithm"], "settle");
  EXPECT_LT(report["final_total_dop"].get<double>(), 1e-5);
  for (const auto& object : report["objects"]) {
    const bool named =
        std::find(report["left_bound"].begin(), report["left_bound"].end(), object["id"]) != report["left_bound"].end();
    EXPECT_EQ(object["within_bound"].get<bool>(), !named) << object["id"];
  }
  EXPECT_EQ(Pilesafe("generate --objects 0 -o " + pile).exit_code, 2);
}

TEST(CliTest, GenerateWritesTheNoiseItAddedAsEachPoseCovariance) {
  const std::string pile = (std::filesystem::temp_directory_path() / "pilesafe_cli_noisy_pile.json").string();
  const RunResult run = Pilesafe("generate --kind box --objects 3 --seed 4 --noise-t 0.01 --noise-r-deg 2 -o " + pile);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto scene = nlohmann::json::parse(Slurp(pile));
  int movable = 0;
  for (const auto& object : scene["objects"]) {
    if (object.value("static", false)) {
      EXPECT_FALSE(object.contains("pose_covariance")) << object["id"];
      continue;
    }
    ++movable;
    const auto& c = object["pose_covariance"];
    ASSERT_EQ(c.size(), 36u) << object["id"];
    const double r = 2.0 * M_PI / 180.0;
    for (int k = 0; k < 36; ++k) {
      const double expected = k % 7 != 0 ? 0.0 : k < 18 ? 1e-4 : r * r;
      EXPECT_NEAR(c[k].get<double>(), expected, 1e-15) << object["id"] << " entry " << k;
    }
  }
  EXPECT_EQ(movable, 3);
  for (const auto& object : scene["truth"]["objects"]) EXPECT_FALSE(object.contains("pose_covariance"));
}

TEST(CliTest, DecideTakesTheSafeThreshold) {
  const std::string stack = (kData / "stack_of_three.json").string();
  RunResult run = Pilesafe("decide --json --p-safe-min 1 " + stack);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["safe"], true);
  EXPECT_EQ(json["p_safe_min"], 1.0);
  EXPECT_EQ(json["ranking"][0]["samples"], 1);
  EXPECT_EQ(json["unexplained"], nlohmann::json::array());
  run = Pilesafe("decide --p-safe-min 1.5 " + stack);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--p-safe-min"), std::string::npos) << run.err;
}

TEST(CliTest, TheClosedLoopSaysWhereItsDetectionsComeFrom) {
  const std::string plank = (kData / "plank_on_tall_box.json").string();
  RunResult run = Pilesafe("unload --detections clouds --noise-t 0.01 " + plank);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("not clouds"), std::string::npos) << run.err;
  run = Pilesafe("unload --detections clouds --detect 2 " + plank);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--detections clouds runs the real one"), std::string::npos) << run.err;
  run = Pilesafe("unload --noise-t 0.01 " + plank);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("apply to --detections noisy, not truth"), std::string::npos) << run.err;
  run = Pilesafe("unload --detections noisy " + plank);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--detections noisy needs --noise-t or --noise-r-deg"), std::string::npos) << run.err;
  run = Pilesafe("unload --json --detections noisy --noise-t 0.0005 --max-steps 1 " + plank);
  EXPECT_EQ(run.exit_code, 0) << run.err;
}

TEST(CliTest, EvalSupportScoresEveryRemovalOfAPile) {
  const RunResult run = Pilesafe("eval support --kinds box --sizes 6 --piles 1 --seed 3 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto rows = nlohmann::json::parse(run.out)["rows"];
  ASSERT_EQ(rows.size(), 1u) << run.out;
  const auto& row = rows[0];
  EXPECT_EQ(row["kind"], "box");
  EXPECT_EQ(row["piles"], 1);
  EXPECT_TRUE(row["seconds"].is_number()) << "each row says how long it took";
  const auto& pilesafe = row["pilesafe"];
  EXPECT_EQ(pilesafe["removals"], 6) << "every object of a pile this small";
  EXPECT_EQ(row["act_only"]["removals"], 6);
  EXPECT_EQ(row["topmost"]["removals"], 1);
  EXPECT_EQ(row["decided"]["removals"], 1) << "decide's one choice on the one pile";
  EXPECT_LE(pilesafe["dangerous"].get<int>(), pilesafe["called_safe"].get<int>());
  // Every removal was tried, the choice among them: it errs only where pilesafe does.
  EXPECT_LE(row["decided"]["dangerous"].get<int>(), pilesafe["dangerous"].get<int>());
  // A consistent pile: decide accepts it, so the accepted score is the whole score.
  EXPECT_EQ(row["refused_piles"], 0);
  EXPECT_EQ(row["pilesafe_accepted"], pilesafe);
  const RunResult tyre = Pilesafe("eval support --kinds tyre --sizes 6 --piles 1");
  EXPECT_EQ(tyre.exit_code, 2);
  EXPECT_EQ(tyre.out, "") << "refused before any row";
  EXPECT_NE(tyre.err.find("tyre"), std::string::npos) << tyre.err;
  const RunResult no_piles = Pilesafe("eval support --kinds box --sizes 6 --piles 0");
  EXPECT_EQ(no_piles.exit_code, 2);
  EXPECT_EQ(no_piles.out, "") << "refused before any row";
  EXPECT_NE(no_piles.err.find("--piles"), std::string::npos) << no_piles.err;
}

TEST(CliTest, RefineLeavesNoOverlap) {
  const std::string out = (std::filesystem::temp_directory_path() / "pilesafe_cli_refined.json").string();
  for (const char* algo : {"dls", "astar"}) {
    const RunResult run = Pilesafe(std::string("refine --json --algo ") + algo + " -o " + out + " " +
                                   (kData / "overlapping_boxes.json").string());
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const auto json = nlohmann::json::parse(run.out);
    EXPECT_EQ(json["success"], true) << algo;
    EXPECT_EQ(json["objects"][0]["translation"], nlohmann::json::parse("[0, 0, 0]")) << "the floor stays";
    const RunResult check = Pilesafe("overlaps --json --tolerance 1e-6 " + out);
    EXPECT_TRUE(nlohmann::json::parse(check.out)["pairs"].empty()) << algo;
  }
  EXPECT_EQ(Pilesafe("refine --algo bfs " + (kData / "overlapping_boxes.json").string()).exit_code, 2);
}

TEST(CliTest, HelpIsThereForEveryCommand) {
  for (const char* args :
       {"--help",        "overlaps --help",     "support --help",      "decide --help",      "generate --help",
        "oracle --help", "eval support --help", "refine --help",       "eval refine --help", "eval decide --help",
        "unload --help", "cell --help",         "scan --help",         "dataset --help",     "train --help",
        "record --help", "replay --help",       "capture info --help", "detect --help",      "eval detect --help",
        "soak --help",   "health --help",       "watch --help",        "publish --help"}) {
    const RunResult run = Pilesafe(args);
    EXPECT_EQ(run.exit_code, 0) << args;
    EXPECT_NE(run.out.find("Usage"), std::string::npos) << args << ": " << run.out;
  }
}

}  // namespace

namespace {

TEST(CliTest, UnloadEmptiesThePileAndPhysicsConfirmsNothingMoved) {
  const RunResult run = Pilesafe("unload --json " + (kData / "plank_on_tall_box.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["totals"]["removed"], 2);
  EXPECT_EQ(json["totals"]["objects_disturbed"], 0) << run.out;
  ASSERT_EQ(json["steps"].size(), 2u);
  EXPECT_EQ(json["steps"][0]["removed"], "plank");
  EXPECT_EQ(json["steps"][0]["expected_cost"], 0.0);
  EXPECT_TRUE(json["totals"]["stopped"].is_null());
}

TEST(CliTest, UnloadNeverCallsAnUnexplainedObjectSafe) {
  // Without friction on the walls the gripped box cannot rest: it is unexplained, the scan is
  // ranked (not refused), and the box is taken only as an unsafe choice.
  const RunResult run =
      Pilesafe("unload --json --no-wall-friction " + (kData / "box_gripped_between_walls.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["totals"]["removed"], 1);
  EXPECT_EQ(json["totals"]["rescans"], 0);
  ASSERT_EQ(json["steps"].size(), 1u);
  EXPECT_EQ(json["steps"][0]["p_safe"], 0.0);
  EXPECT_TRUE(json["totals"]["stopped"].is_null());
}

// Each scan's input is kept for replay: the noisy detection, with the pile's truth beside it.
TEST(CliTest, UnloadSavesEveryScanWithTheTruthBesideIt) {
  const auto folder = std::filesystem::temp_directory_path() / "pilesafe_cli_scans";
  std::filesystem::remove_all(folder);
  const RunResult run = Pilesafe("unload --json --detections noisy --noise-t 0.005 --noise-r-deg 0.5 --save-scans " +
                                 folder.string() + " " + (kData / "plank_on_tall_box.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  const int scans = json["totals"]["removed"].get<int>() + json["totals"]["rescans"].get<int>();
  for (int scan = 1; scan <= scans; ++scan) {
    const auto path = folder / ("scan_" + std::to_string(scan) + ".json");
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const pilesafe::SceneFile saved = pilesafe::ReadSceneFile(path);
    ASSERT_FALSE(saved.truth.empty()) << path;
    ASSERT_EQ(saved.scene.objects.size(), saved.truth.size());
    bool noisy = false;
    for (size_t i = 0; i < saved.truth.size(); ++i) {
      if (!saved.truth[i].is_static) noisy |= saved.scene.objects[i].pose.p_WB != saved.truth[i].pose.p_WB;
    }
    EXPECT_TRUE(noisy) << path << ": the detection is the truth";
  }
  EXPECT_FALSE(std::filesystem::exists(folder / ("scan_" + std::to_string(scans + 1) + ".json")));
  std::filesystem::remove_all(folder);
}

TEST(CliTest, UnloadTopmostKnocksThePlankOverWherePilesafeDoesNot) {
  const RunResult run = Pilesafe("unload --json --policy topmost " + (kData / "plank_on_tall_box.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  ASSERT_GE(json["steps"].size(), 1u);
  EXPECT_EQ(json["steps"][0]["removed"], "tall");
  EXPECT_EQ(json["steps"][0]["moved"], nlohmann::json::parse(R"(["plank"])"));
  EXPECT_EQ(json["steps"][0]["expected_to_move"], nlohmann::json::parse(R"(["plank"])")) << "pilesafe foresaw it";
  EXPECT_EQ(json["totals"]["removed"], 2);
}

TEST(CliTest, UnloadOracleTellsWhatEachCandidateWouldHaveMoved) {
  const RunResult run = Pilesafe("unload --json --oracle --max-steps 1 " + (kData / "stack_of_three.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  ASSERT_EQ(json["steps"].size(), 1u);
  std::map<std::string, int> moved;
  for (const auto& candidate : json["steps"][0]["annotation"]["candidates"]) {
    moved[candidate["id"]] = candidate["moved"];
    EXPECT_TRUE(candidate["z"].is_number() && candidate["p_safe"].is_number()) << candidate.dump();
  }
  EXPECT_EQ(moved, (std::map<std::string, int>{{"bottom", 2}, {"middle", 1}, {"top", 0}})) << run.out;
  EXPECT_EQ(json["steps"][0]["removed"], "top");
}

// The thesis' Fig. 5.15 loop: after every removal the Kinect rescans and a new incomplete
// detection of the visible layer is decided by ICSO with the shipped model.
TEST(CliTest, UnloadWithIncompleteDetectionRedetectsAfterEveryRemoval) {
  const std::string pile = (std::filesystem::temp_directory_path() / "pilesafe_cli_icso_pile.json").string();
  ASSERT_EQ(Pilesafe("generate --kind box --objects 6 --seed 3 -o " + pile).exit_code, 0);
  const RunResult run = Pilesafe("unload --json --detect 3 " + pile);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["totals"]["removed"], 6);
  ASSERT_EQ(json["steps"].size(), 6u);
  EXPECT_EQ(json["steps"][0]["mode"], "icso");
  EXPECT_EQ(json["steps"][0]["detected"], 3);
  for (const auto& step : json["steps"]) {
    EXPECT_LE(step["detected"].get<int>(), 3);
    EXPECT_GE(step["detected"].get<int>(), 1);
  }
  EXPECT_EQ(json["steps"][5]["detected"], 1) << "the last object alone";
}

// The capture commands end to end on an idle loopback domain of their own: nothing is
// published, so the capture holds the header of every topic and no sample.
TEST(CliTest, RecordThenCaptureInfo) {
  const std::string config = WriteTemp("pilesafe_capture_config.json",
                                       R"({"dds": {"domain_id": 50,
      "qos_file": ")" + std::string(PILESAFE_DEPLOY_DIR) +
                                           R"(/dds/pilesafe_qos.xml", "participant_profile": "pilesafe_loopback"}})");
  const std::string capture = (std::filesystem::temp_directory_path() / "pilesafe_cli.capture").string();
  RunResult run = Pilesafe("record --json --seconds 0.5 --config " + config + " -o " + capture);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["samples"], 0);
  run = Pilesafe("capture info --json " + capture);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto info = nlohmann::json::parse(run.out);
  EXPECT_EQ(info["topics"].size(), 16u);
  EXPECT_EQ(info["samples"], 0);
  const std::string mcap = capture + ".mcap";
  run = Pilesafe("capture export --json --mcap -o " + mcap + " " + capture);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["topics"].size(), 16u) << "a channel per recorded topic";
  run = Pilesafe("capture export -o " + mcap + " " + capture);
  EXPECT_EQ(run.exit_code, 2) << "no format named";
  EXPECT_NE(run.err.find("--mcap"), std::string::npos) << run.err;
  // Recorded as MCAP: the capture beside it is exported when recording ends, then removed.
  std::filesystem::remove(mcap);
  run = Pilesafe("record --format mcap --seconds 0.3 --config " + config + " -o " + mcap);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream in(mcap, std::ios::binary);
  std::string magic(8, '\0');
  in.read(magic.data(), 8);
  EXPECT_EQ(magic, std::string("\x89MCAP0\r\n", 8));
  EXPECT_FALSE(std::filesystem::exists(mcap + ".capture"));
  std::filesystem::remove(mcap);
  run = Pilesafe("record --seconds 0.1 --config " + config + " -o " + capture + " rt/pilesafe/nowhere");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("rt/pilesafe/nowhere"), std::string::npos) << run.err;
  run = Pilesafe("capture info " + WriteTemp("pilesafe_not_a.capture", "hello"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("not a pilesafe capture"), std::string::npos) << run.err;
  std::filesystem::remove(capture);
}

TEST(CliTest, UnloadRejectsAnUnknownPolicy) {
  const RunResult run = Pilesafe("unload --policy greedy " + (kData / "stack_of_three.json").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("greedy"), std::string::npos) << run.err;
}

}  // namespace

namespace {

TEST(CliTest, ScanWritesAPcdAndSaysWhatItSees) {
  const std::string pcd =
      (std::filesystem::temp_directory_path() / ("scan_" + std::to_string(getpid()) + ".pcd")).string();
  // The stack seen from 3 m away along −x, 0.6 m up, looking back at it.
  const RunResult run = Pilesafe("scan --json --sensor sr4000 --pose 3 0 0.6 0 0 180 -o " + pcd + " " +
                                 (kData / "stack_of_three.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["width"], 176);
  EXPECT_EQ(json["height"], 144);
  EXPECT_GT(json["points"].get<int>(), 1000);
  for (const char* id : {"bottom", "middle", "top"}) EXPECT_GT(json["visible"][id].get<double>(), 0.8) << id;
  EXPECT_FALSE(json["visible"].contains("floor")) << "static objects are not listed";
  EXPECT_GT(std::filesystem::file_size(pcd), 176u * 144u * 20u);
  std::filesystem::remove(pcd);

  const RunResult bad = Pilesafe("scan --sensor radar -o " + pcd + " " + (kData / "stack_of_three.json").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("radar"), std::string::npos);
}

}  // namespace

namespace {

TEST(CliTest, UnloadFromCloudsEmptiesASmallPileOfCartons) {
  const std::string pile =
      (std::filesystem::temp_directory_path() / ("cartons_" + std::to_string(getpid()) + ".json")).string();
  ASSERT_EQ(Pilesafe("generate --kind carton --objects 4 --seed 3 -o " + pile).exit_code, 0);
  const RunResult run = Pilesafe("unload --json --detections clouds " + pile);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["totals"]["removed"], 4) << run.out;
  for (const auto& step : json["steps"]) {
    EXPECT_EQ(step["mode"], "icso") << "a detection from clouds is incomplete";
    EXPECT_TRUE(step.contains("removed") || step.contains("missed")) << step.dump();
  }
  std::filesystem::remove(pile);
}

TEST(CliTest, DetectFindsTheCartonsOfAScanAndRefusesBadInputByName) {
  const auto dir = std::filesystem::temp_directory_path() / ("detect_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string pile = (dir / "pile.json").string();
  const std::string pcd = (dir / "scan.pcd").string();
  const std::string detection = (dir / "detection.json").string();
  ASSERT_EQ(Pilesafe("generate --kind carton --objects 3 --seed 5 -o " + pile).exit_code, 0);
  ASSERT_EQ(Pilesafe("scan --sensor kinect --pose 0.5 0 1.6 0 35 180 -o " + pcd + " " + pile).exit_code, 0);
  const RunResult run = Pilesafe("detect --json -o " + detection + " " + pcd);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  ASSERT_GE(json["objects"].size(), 1u) << run.out;
  EXPECT_LE(json["objects"].size(), 3u) << run.out;
  const pilesafe::Scene scene = pilesafe::ReadScene(detection);
  EXPECT_FALSE(scene.complete);
  int detected = 0;
  for (const auto& object : scene.objects) {
    if (object.is_static) continue;
    ++detected;
    EXPECT_GT(object.pose_covariance[0], 0.0) << object.id << " carries its uncertainty";
  }
  EXPECT_EQ(detected, static_cast<int>(json["objects"].size()));

  const RunResult missing = Pilesafe("detect -o " + detection + " " + (dir / "nothing.pcd").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nothing.pcd"), std::string::npos) << missing.err;
  const std::string catalogue =
      WriteTemp("catalogue_barrel.json", R"([{"barrel": {"end_radius": 0.2, "mid_radius": 0.25, "height": 0.5}}])");
  const RunResult barrel = Pilesafe("detect --catalogue " + catalogue + " -o " + detection + " " + pcd);
  EXPECT_EQ(barrel.exit_code, 2);
  EXPECT_NE(barrel.err.find("barrel"), std::string::npos) << barrel.err;
  std::filesystem::remove_all(dir);
  std::filesystem::remove(catalogue);
}

TEST(CliTest, GenerateDetectKeepsVisibleObjectsAndSavesTheScan) {
  const auto dir = std::filesystem::temp_directory_path() / ("detect_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string scene = (dir / "pile.json").string();
  const RunResult run = Pilesafe("generate --json --kind box --objects 8 --seed 4 --detect 3 -o " + scene);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(Slurp(scene));
  EXPECT_EQ(json["complete"], false);
  EXPECT_EQ(json["points"], "pile.pcd");
  EXPECT_TRUE(std::filesystem::exists(dir / "pile.pcd"));
  int movable = 0;
  for (const auto& o : json["objects"]) movable += o.contains("static") && o["static"] == true ? 0 : 1;
  EXPECT_EQ(movable, 3);
  EXPECT_EQ(json["truth"]["objects"].size(), 14u) << "8 objects and the 6 static parts";
  EXPECT_EQ(json["generator"]["detect"], 3);
  // pilesafe decide takes the shipped classifier and the scan for an incomplete detection.
  const RunResult decide = Pilesafe("decide --json " + scene);
  ASSERT_EQ(decide.exit_code, 0) << decide.err;
  const auto ranking = nlohmann::json::parse(decide.out);
  EXPECT_EQ(ranking["mode"], "icso");
  EXPECT_EQ(ranking["worlds"], 29) << "3 detected objects";
  ASSERT_EQ(ranking["ranking"].size(), 3u);
  for (const auto& r : ranking["ranking"]) {
    EXPECT_GE(r["p_safe"].get<double>(), 0.0);
    EXPECT_LE(r["p_safe"].get<double>(), 1.0);
  }
  EXPECT_EQ(ranking["probabilities"].size(), 6u);
  std::filesystem::remove_all(dir);
}

TEST(CliTest, DatasetTrainAndDecideWithTheModel) {
  const auto dir = std::filesystem::temp_directory_path() / ("learn_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  RunResult run =
      Pilesafe("dataset --json --kinds box --piles 3 --objects 10 --detect 3 --subsets 2 --jobs 2 -o " + dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto report = nlohmann::json::parse(run.out);
  const auto& box = report["kinds"][0];
  EXPECT_EQ(box["pairs"].get<int>(), box["piles"].get<int>() * 2 * 6) << "2 subsets of 3 objects: 6 ordered pairs each";
  const std::string csv = (dir / "box.csv").string();
  EXPECT_EQ(Slurp(csv).rfind("# pilesafe pairs: definition=pilesafe-pair-v1", 0), 0u);

  // So few pairs may hold no support at all: label every third row supporting, so that both
  // classes are in every fold (this test checks the plumbing, not what is learnt).
  std::string text = Slurp(csv);
  for (size_t line = 0, at = text.find('\n', text.find('\n') + 1); at + 1 < text.size(); ++line) {
    const size_t end = text.find('\n', at + 1);
    if (line % 3 == 0) text[end - 1] = '1';
    at = end;
  }
  const std::string pairs = WriteTemp("pilesafe_pairs.csv", text);
  const std::string model = (dir / "model.json").string();
  run = Pilesafe("train --json --classifier gbt --trees 10 --folds 2 -o " + model + " " + pairs);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto trained = nlohmann::json::parse(run.out);
  EXPECT_EQ(trained["classifier"], "boosted_trees");
  EXPECT_TRUE(trained.contains("cross_validation"));
  EXPECT_TRUE(std::filesystem::exists(model));

  const std::string scene = (dir / "pile.json").string();
  ASSERT_EQ(Pilesafe("generate --kind box --objects 10 --seed 9 --detect 4 -o " + scene).exit_code, 0);
  run = Pilesafe("decide --json --model " + model + " " + scene);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto decided = nlohmann::json::parse(run.out);
  EXPECT_EQ(decided["mode"], "icso");
  EXPECT_EQ(decided["worlds"], 355) << "4 detected objects (thesis Table 5.2)";
  EXPECT_EQ(decided["ranking"].size(), 4u);

  // Another feature definition is refused by name, both as pairs and as a model.
  std::string other = text;
  other.replace(other.find("pilesafe-pair-v1"), 16, "pilesafe-pair-v0");
  run = Pilesafe("train -o " + model + " " + WriteTemp("pilesafe_pairs_v0.csv", other));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("'pilesafe-pair-v0'"), std::string::npos) << run.err;
  std::string model_text = Slurp(model);
  model_text.replace(model_text.find("pilesafe-pair-v1"), 16, "pilesafe-pair-v0");
  run = Pilesafe("decide --model " + WriteTemp("pilesafe_model_v0.json", model_text) + " " + scene);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("retrain"), std::string::npos) << run.err;
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

TEST(CliTest, GenerateCountMakesTheSamePilesOnTwoThreadsAsOneByOne) {
  const auto dir = std::filesystem::temp_directory_path() / ("batch_" + std::to_string(getpid()));
  const RunResult run =
      Pilesafe("generate --json --kind box --objects 4 --seed 20 --count 3 --jobs 2 -o " + dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["piles"], 3);
  EXPECT_TRUE(json["failed"].empty());
  EXPECT_NE(run.err.find("[3/3]"), std::string::npos) << "progress on stderr";
  for (int seed = 20; seed < 23; ++seed) {
    const auto single = dir / ("single_" + std::to_string(seed) + ".json");
    ASSERT_EQ(
        Pilesafe("generate --kind box --objects 4 --seed " + std::to_string(seed) + " -o " + single.string()).exit_code,
        0);
    EXPECT_EQ(Slurp(dir / ("box_4_" + std::to_string(seed) + ".json")), Slurp(single)) << seed;
  }
  std::filesystem::remove_all(dir);
}

// Two shards into one folder make the piles one unsharded run makes, each once.
TEST(CliTest, GenerateAndDatasetShardsTogetherDoWhatOneRunDoes) {
  const auto dir = std::filesystem::temp_directory_path() / ("shards_" + std::to_string(getpid()));
  for (const char* shard : {"0/2", "1/2"}) {
    const RunResult run = Pilesafe(std::string("generate --json --kind box --objects 4 --seed 30 --count 3 --shard ") +
                                   shard + " -o " + (dir / "piles").string());
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(nlohmann::json::parse(run.out)["piles"], std::string(shard) == "0/2" ? 2 : 1) << shard;
  }
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "piles")) files += entry.is_regular_file();
  EXPECT_EQ(files, 3);
  for (int seed = 30; seed < 33; ++seed) {
    EXPECT_TRUE(std::filesystem::exists(dir / "piles" / ("box_4_" + std::to_string(seed) + ".json"))) << seed;
  }
  EXPECT_EQ(Pilesafe("generate --kind box --objects 4 --count 3 --shard 2/2 -o " + dir.string()).exit_code, 2);

  // The pair rows of the shards are the rows of one run, each once.
  const auto rows = [](const std::filesystem::path& csv) {  // after the two header lines
    std::multiset<std::string> out;
    std::istringstream lines(Slurp(csv));
    int n = 0;
    for (std::string line; std::getline(lines, line);) {
      if (++n > 2) out.insert(line);
    }
    return out;
  };
  const std::string dataset = "dataset --kinds box --piles 3 --objects 6 --detect 3 --subsets 2 --seed 40 ";
  ASSERT_EQ(Pilesafe(dataset + "-o " + (dir / "all").string()).exit_code, 0);
  ASSERT_EQ(Pilesafe(dataset + "--shard 0/2 -o " + (dir / "s0").string()).exit_code, 0);
  ASSERT_EQ(Pilesafe(dataset + "--shard 1/2 -o " + (dir / "s1").string()).exit_code, 0);
  std::multiset<std::string> both = rows(dir / "s0" / "box.csv");
  both.merge(rows(dir / "s1" / "box.csv"));
  EXPECT_EQ(both, rows(dir / "all" / "box.csv"));
  EXPECT_GT(both.size(), 1u);
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

TEST(CliTest, EvalNoiseRunsEveryPolicyAndMergesItsShards) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string part0 = (dir / "pilesafe_noise_0.json").string(), part1 = (dir / "pilesafe_noise_1.json").string();
  const std::string base =
      "eval noise --sizes 3 --kinds box --piles 1 --noise-t 0 0.01 --noise-r-deg 0 1 --policies pilesafe topmost ";
  ASSERT_EQ(Pilesafe(base + "--shard 0/2 -o " + part0).exit_code, 0);
  ASSERT_EQ(Pilesafe(base + "--shard 1/2 -o " + part1).exit_code, 0);
  const auto shard0 = nlohmann::json::parse(Slurp(part0));
  ASSERT_EQ(shard0["runs"].size(), 2u) << "σ = 0 only: one pile, two policies";
  EXPECT_EQ(shard0["runs"][0]["noise_t"], 0.0);
  const std::string merged = (dir / "pilesafe_noise_merged.json").string();
  const auto plots = dir / "pilesafe_noise_plots";
  std::filesystem::remove_all(plots);
  ASSERT_EQ(
      Pilesafe("eval noise --merge " + part0 + " " + part1 + " -o " + merged + " --plots " + plots.string()).exit_code,
      0);
  const auto report = nlohmann::json::parse(Slurp(merged));
  // One block per policy, one line per σ: "objects σ_t(cm) removals_that_moved piles".
  const std::string data = Slurp((plots / "eval_noise.dat").string());
  EXPECT_NE(data.find("\n3 0 "), std::string::npos) << data;
  EXPECT_NE(data.find("\n3 1 "), std::string::npos) << data;
  EXPECT_NE(Slurp((plots / "eval_noise.gp").string()).find("title 'topmost'"), std::string::npos);
  ASSERT_EQ(report["runs"].size(), 4u);
  ASSERT_EQ(report["rows"].size(), 4u) << "two σ by two policies";
  for (const auto& row : report["rows"]) {
    EXPECT_EQ(row["piles"], 1);
    EXPECT_EQ(row["unloaded_to_the_end"], 1) << row.dump();
    if (row["policy"] == "pilesafe" && row["noise_t"] == 0.01) EXPECT_GE(row["fewest_samples"], 16);
    if (row["policy"] == "pilesafe") EXPECT_TRUE(row.contains("first_scan_bullet_moves")) << row.dump();
  }
  EXPECT_EQ(Pilesafe(base + "--shard 2/2").exit_code, 2) << "a shard index out of range";
}

}  // namespace

namespace {

// Both detectors on the same scans: FPFH-NDT-PE only where every object has a template.
TEST(CliTest, EvalDetectComparesTheBaselineOnCataloguePilesOnly) {
  const auto dir = std::filesystem::temp_directory_path() / ("eval_detect_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  const std::string report_path = (dir / "detect.json").string();
  std::filesystem::create_directories(dir);
  const RunResult run = Pilesafe(
      "eval detect --kinds carton box --piles 1 --objects 4 --sensors kinect --distances 1.5 "
      "--seed 21 --plots " +
      (dir / "plots").string() + " -o " + report_path);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto report = nlohmann::json::parse(Slurp(report_path));
  std::set<std::pair<std::string, std::string>> cells;
  for (const auto& row : report["rows"])
    cells.insert({row["kind"].get<std::string>(), row["method"].get<std::string>()});
  const std::set<std::pair<std::string, std::string>> expected = {
      {"box", "pilesafe"}, {"carton", "fpfh-ndt"}, {"carton", "pilesafe"}};
  EXPECT_EQ(cells, expected);
  ASSERT_EQ(report["comparison"].size(), 1u);
  EXPECT_EQ(report["comparison"][0]["kind"], "carton");
  EXPECT_NE(Slurp((dir / "plots" / "eval_detect.gp").string()).find("title 'fpfh-ndt'"), std::string::npos);
  EXPECT_FALSE(Slurp((dir / "plots" / "eval_detect.dat").string()).empty());
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

// Each shard's --json (or -o) report, merged with --merge, has the rows of one unsharded run.
// The time columns are left out of the comparison; everything else must be equal.
TEST(CliTest, EvalShardsMergeIntoWhatOneRunReports) {
  const auto dir = std::filesystem::temp_directory_path() / ("eval_shards_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto untimed = [](nlohmann::json rows) {
    for (auto& row : rows) {
      for (const char* key : {"seconds", "mean_ms", "median_ms"}) row.erase(key);
    }
    return rows;
  };
  const std::string model = (kData / ".." / ".." / "deploy" / "models" / "support_random_forest.json").string();
  struct Eval {
    std::string command, output;  // output: "--json" to stdout, else "-o FILE"
  };
  for (const Eval& eval : {
           Eval{"eval refine --sizes 4 6 --piles 3 --kind box --seed 3", "--json"},
           Eval{"eval support --kinds box cylinder --sizes 4 --piles 3 --seed 5", "--json"},
           Eval{"eval decide --models " + model + " --kinds box --piles 3 --objects 6 --detect 3 --seed 77", "--json"},
           Eval{"eval detect --kinds box --piles 3 --objects 6 --sensors kinect --distances 1.5 --seed 9", "-o"},
       }) {
    const auto report = [&](const std::string& args, const std::string& name) {
      const std::string path = (dir / name).string();
      const RunResult run = Pilesafe(args + (eval.output == "-o" ? " -o " + path : " --json"));
      EXPECT_EQ(run.exit_code, 0) << args << "\n" << run.err;
      if (eval.output != "-o") std::ofstream(path) << run.out;
      return path;
    };
    const auto all = nlohmann::json::parse(Slurp(report(eval.command, "all.json")));
    const std::string part0 = report(eval.command + " --shard 0/2", "s0.json");
    const std::string part1 = report(eval.command + " --shard 1/2", "s1.json");
    const std::string verb = eval.command.substr(0, eval.command.find(' ', 5));
    const auto merged = nlohmann::json::parse(Slurp(report(verb + " --merge " + part1 + " " + part0, "merged.json")));
    ASSERT_FALSE(all["rows"].empty()) << eval.command;
    EXPECT_EQ(untimed(merged["rows"]), untimed(all["rows"])) << eval.command;
    const auto one = nlohmann::json::parse(Slurp(part0));
    EXPECT_NE(untimed(one["rows"]), untimed(all["rows"])) << eval.command << ": a shard alone is not the whole";
    // A shard missing, or one shard twice, is refused with the shard named.
    RunResult run = Pilesafe(verb + " --merge " + part0);
    EXPECT_EQ(run.exit_code, 2) << verb;
    EXPECT_NE(run.err.find("shard 1/2 is missing"), std::string::npos) << run.err;
    run = Pilesafe(verb + " --merge " + part0 + " " + part0);
    EXPECT_EQ(run.exit_code, 2) << verb;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
