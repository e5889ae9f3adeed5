// pilesafe: the command-line tool over scene files (DDS only in `pilesafe cell`).
//
// Exit codes: 0 success, 2 bad usage or bad input (message names the file and the
// problem), 1 internal failure. Results go to stdout (text, or one JSON document with
// --json); logs and errors go to stderr.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <thread>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "core/common/input_error.h"
#include "tools/pilesafe/commands.h"

namespace {

constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

// The refinement search's --actions and --heuristic-weight (pilesafe refine, eval refine).
void AddSearchOptions(CLI::App* command, std::string* actions, double* heuristic_weight) {
  command
      ->add_option("--actions", *actions,
                   "escape: the deepest penetrating pair's moves, and a wedged object's move out of all its "
                   "penetrations at once; deepest: the deepest pair's moves only; every: every pair's (the thesis)")
      ->check(CLI::IsMember({"every", "deepest", "escape"}))
      ->capture_default_str();
  command->add_option("--heuristic-weight", *heuristic_weight, "A*: f = g + w·h (the thesis: 1)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pilesafe::cli;
  CLI::App app{
      "pilesafe: which object can a robot take out of a pile without bringing the rest down.\n"
      "World frame: right-handed, z up; SI units (metres, kilograms, seconds, radians)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pilesafe 0.1.0");

  OverlapsOptions overlaps;
  CLI::App* overlaps_cmd =
      app.add_subcommand("overlaps", "List every pair of objects that inter-penetrate (exact separating-axis test).");
  overlaps_cmd->add_option("scene", overlaps.scene_path, "Scene file (JSON)")->required();
  overlaps_cmd->add_option("--tolerance", overlaps.tolerance, "Report pairs penetrating deeper than this, metres")
      ->capture_default_str();
  overlaps_cmd->add_flag("--json", overlaps.json, "Print one JSON document on stdout");

  // The commands that take one scene file and --json.
  const auto add_scene_command = [&app](const char* name, const char* description, const char* scene_help,
                                        SceneOptions* options) {
    CLI::App* command = app.add_subcommand(name, description);
    command->add_option("scene", options->scene_path, scene_help)->required();
    command->add_flag("--json", options->json, "Print one JSON document on stdout");
    return command;
  };
  SceneOptions support;
  OracleCommandOptions oracle;
  DecideOptions decide;
  CLI::App* support_cmd =
      add_scene_command("support", "Contacts, ACT and direct SUPPORT relations of a complete scene (thesis 5.2).",
                        "Scene file (JSON)", &support);
  CLI::App* decide_cmd = add_scene_command(
      "decide",
      "Rank the movable objects by the cost of removing them, safest first: CSO for a complete scene, ICSO "
      "(learned support probabilities over possible worlds) for an incomplete one or with --model.",
      "Scene file (JSON)", &decide);
  decide_cmd
      ->add_option("--model", decide.model,
                   "Support classifier (pilesafe train); default for incomplete scenes: "
                   "deploy/models/support_random_forest.json")
      ->check(CLI::ExistingFile);
  CLI::App* oracle_cmd = add_scene_command(
      "oracle",
      "For each movable object: remove it in Bullet, simulate (2 s by default), list what moved (> 2 cm or > 5°); "
      "first, what moves with nothing removed.",
      "Scene file (JSON); its truth is used when present", &oracle);
  oracle_cmd->add_option("--seconds", oracle.seconds, "Simulated time after each removal, seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();

  // The closed loop: offline (unload) and over DDS (cell) share their options.
  const auto add_unload_options = [](CLI::App* command, UnloadCommandOptions* o) {
    command->add_option("scene", o->scene_path, "Scene file of a resting pile (pilesafe generate)")->required();
    command->add_option("--policy", o->loop.policy, "pilesafe (best ranked), topmost (highest centroid) or random")
        ->check(CLI::IsMember({"pilesafe", "topmost", "random"}))
        ->capture_default_str();
    command->add_option("--noise-t", o->cell.noise_t, "Detections' position noise sigma, metres")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--noise-r-deg", o->cell.noise_r_deg, "Detections' roll-pitch-yaw noise sigma, degrees")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command
        ->add_option("--miss-rate", o->cell.miss_rate,
                     "Probability that a detection misses an object (incomplete: decided by ICSO)")
        ->check(CLI::Range(0.0, 0.99))
        ->capture_default_str();
    command
        ->add_option("--detect", o->cell.detect_visible,
                     "Each detection keeps M objects of what the Kinect sees (the thesis' incomplete detection, "
                     "decided by ICSO)")
        ->check(CLI::Range(1, 100));
    command->add_option("--seed", o->cell.seed, "Seed of the detections' noise and the random policy")
        ->capture_default_str();
    command->add_option("--max-steps", o->loop.max_steps, "Stop after this many removals")->capture_default_str();
    command->add_option("--save-stop", o->loop.stop_scene_path,
                        "When the loop stops for want of a ranking, write the last detection to this scene file");
    command->add_flag("--json", o->json, "Print one JSON document on stdout");
  };
  UnloadCommandOptions unload;
  CLI::App* unload_cmd = app.add_subcommand(
      "unload", "Offline closed loop without DDS: decide, remove in Bullet, settle, rescan, until the pile is empty.");
  add_unload_options(unload_cmd, &unload);
  unload_cmd
      ->add_option("--model", unload.model, "Support classifier for incomplete detections (default: the shipped one)")
      ->check(CLI::ExistingFile);
  unload_cmd->add_flag("--wall-friction", unload.wall_friction,
                       "The complete-set analysis with friction on the container walls' vertical planes, where "
                       "the design's statics gives normal force only (default: off)");
  CellCommandOptions cell;
  CLI::App* cell_cmd = app.add_subcommand(
      "cell", "The simulated cell over DDS: publishes detections, takes pilesafed's candidates, removes in Bullet.");
  add_unload_options(cell_cmd, &cell.unload);
  cell_cmd->add_option("--config", cell.config_path, "Service config naming the DDS domain and profile")
      ->required()
      ->check(CLI::ExistingFile);
  cell_cmd->add_flag("!--no-cloud", cell.publish_cloud, "Do not publish a simulated Kinect cloud with each scan");
  cell_cmd->add_option("--timeout-s", cell.timeout_s, "Seconds to wait for the services and for each decision")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();

  ScanOptions scan;
  CLI::App* scan_cmd = app.add_subcommand(
      "scan", "A simulated range scan of a scene (kinect, sr4000, fotonic, sick_lms200), written as PCD.");
  scan_cmd->add_option("scene", scan.scene_path, "Scene file (JSON)")->required();
  scan_cmd->add_option("--sensor", scan.sensor, "kinect, sr4000, fotonic or sick_lms200")
      ->check(CLI::IsMember({"kinect", "sr4000", "fotonic", "sick_lms200"}))
      ->capture_default_str();
  scan_cmd
      ->add_option("--pose", scan.pose,
                   "Sensor pose X Y Z ROLL PITCH YAW (metres, degrees about fixed x, y, z; sensor x forward, "
                   "z up); default 1.5 m in front of the open end, 1.6 m high, looking in, 20 degrees down")
      ->expected(6);
  scan_cmd->add_option("--seed", scan.seed, "Seed of the range noise")->capture_default_str();
  scan_cmd->add_option("-o,--output", scan.output, "PCD file to write (x, y, z, intensity, label)")->required();
  scan_cmd->add_flag("--json", scan.json, "Print one JSON document on stdout");

  RefineCommandOptions refine;
  CLI::App* refine_cmd = app.add_subcommand(
      "refine", "Resolve inter-penetrations by minimum translations of the movable objects (thesis ch. 4).");
  refine_cmd->add_option("scene", refine.scene_path, "Scene file (JSON)")->required();
  refine_cmd->add_option("--algo", refine.algorithm, "astar (default) or dls (depth-limited search)")
      ->check(CLI::IsMember({"dls", "astar"}))
      ->capture_default_str();
  refine_cmd->add_option("--max-nodes", refine.max_nodes, "Expanded-node limit")->capture_default_str();
  refine_cmd->add_option("--max-depth", refine.max_depth, "Depth limit (dls)")->capture_default_str();
  AddSearchOptions(refine_cmd, &refine.actions, &refine.heuristic_weight);
  refine_cmd->add_option("-o,--output", refine.output, "Write the refined scene here");
  refine_cmd->add_flag("--json", refine.json, "Print one JSON document on stdout");

  GenerateOptions generate;
  CLI::App* generate_cmd = app.add_subcommand(
      "generate", "Drop objects into a 20-foot container with Bullet until they rest; write the scene.");
  generate_cmd->add_option("--kind", generate.kind, "box, cylinder, barrel or mix")
      ->check(CLI::IsMember(kPileKinds))
      ->capture_default_str();
  generate_cmd->add_option("--objects", generate.objects, "Number of objects, 1 to 100")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  generate_cmd->add_option("--seed", generate.seed, "Random seed")->capture_default_str();
  generate_cmd
      ->add_option("--noise-t", generate.noise_t,
                   "Gaussian σ of each position component, metres (thesis: 0.05); truth keeps the rest poses")
      ->capture_default_str();
  generate_cmd
      ->add_option("--noise-r-deg", generate.noise_r_deg,
                   "Gaussian σ of each roll-pitch-yaw angle, degrees (thesis: 5)")
      ->capture_default_str();
  generate_cmd
      ->add_option("--detect", generate.detect,
                   "Keep only M objects drawn from what a Kinect at the open end sees (complete: false); "
                   "the scan goes beside the scene as FILE.pcd")
      ->check(CLI::PositiveNumber);
  generate_cmd
      ->add_option("--count", generate.count,
                   "Generate this many piles (seeds SEED, SEED+1, ...) into the folder given by -o, "
                   "named KIND_N_SEED.json, with progress on stderr")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  generate_cmd->add_option("--jobs", generate.jobs, "Threads for --count (one Bullet world each)")
      ->check(CLI::Range(1, 64))
      ->default_val(std::max(1u, std::thread::hardware_concurrency()));
  generate_cmd->add_option("-o,--output", generate.output, "Scene file to write (a folder with --count)")->required();
  generate_cmd->add_flag("--json", generate.json, "Print one JSON document on stdout");

  DatasetOptions dataset;
  CLI::App* dataset_cmd = app.add_subcommand(
      "dataset",
      "Labelled pairs for the ICSO support classifier: generated piles, a simulated Kinect scan each, incomplete "
      "detections from the visible layer, labels from the CSO cascade of the complete pile. Writes KIND.csv per kind.");
  dataset_cmd->add_option("--kinds", dataset.kinds, "Kinds of pile")
      ->check(CLI::IsMember(kPileKinds))
      ->capture_default_str();
  dataset_cmd->add_option("--piles", dataset.piles, "Piles per kind")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  dataset_cmd->add_option("--objects", dataset.objects, "Objects per pile")
      ->check(CLI::Range(2, 100))
      ->capture_default_str();
  dataset_cmd->add_option("--detect", dataset.detected, "Objects per incomplete detection (m)")
      ->check(CLI::Range(2, 10))
      ->capture_default_str();
  dataset_cmd->add_option("--subsets", dataset.subsets, "Detections drawn per pile")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  dataset_cmd->add_option("--seed", dataset.seed, "First pile seed")->capture_default_str();
  dataset_cmd->add_option("--jobs", dataset.jobs, "Threads")
      ->check(CLI::Range(1, 64))
      ->default_val(std::max(1u, std::thread::hardware_concurrency()));
  dataset_cmd->add_option("--sigma", dataset.sigma, "σ of the activation kernel, metres")->capture_default_str();
  dataset_cmd->add_option("--offset", dataset.offset, "d: probe distance from the centroid, metres")
      ->capture_default_str();
  dataset_cmd->add_option("--cutoff", dataset.cutoff, "Kernel truncated beyond this many σ")->capture_default_str();
  dataset_cmd->add_option("-o,--output", dataset.output, "Folder to write")->required();
  dataset_cmd->add_flag("--json", dataset.json, "Print one JSON document on stdout");

  TrainOptions train;
  CLI::App* train_cmd = app.add_subcommand(
      "train", "Train a support classifier on pair files, cross-validate it by pile, and write the model file.");
  train_cmd->add_option("pairs", train.inputs, "Pair files of `pilesafe dataset`")
      ->required()
      ->check(CLI::ExistingFile);
  train_cmd->add_option("--classifier", train.classifier, "random_forest (rf), boosted_trees (gbt) or svm")
      ->check(CLI::IsMember({"random_forest", "rf", "boosted_trees", "gbt", "svm"}))
      ->capture_default_str();
  train_cmd->add_option("--trees", train.trees, "Trees of the forest, or boosting rounds")
      ->check(CLI::Range(1, 5000))
      ->capture_default_str();
  train_cmd->add_option("--max-depth", train.max_depth, "Depth of the trees")
      ->check(CLI::Range(1, 30))
      ->capture_default_str();
  train_cmd->add_option("--folds", train.folds, "Cross-validation folds; 0 or 1 for none")
      ->check(CLI::Range(0, 20))
      ->capture_default_str();
  train_cmd->add_option("--max-train", train.max_train, "Pairs to train on, subsampled; default all (8000 for svm)");
  train_cmd->add_flag("--learning-curve", train.learning_curve, "Also measure success against training size");
  train_cmd->add_option("--seed", train.seed, "Seed of subsampling and training")->capture_default_str();
  train_cmd->add_option("-o,--output", train.output, "Model file to write")->required();
  train_cmd->add_flag("--json", train.json, "Print one JSON document on stdout");

  RecordOptions record;
  CLI::App* record_cmd = app.add_subcommand(
      "record", "Record DDS topics as received (raw serialized samples) into a capture file; Ctrl-C stops.");
  record_cmd->add_option("topics", record.topics, "Topics to record (default: every pilesafe topic)");
  record_cmd->add_option("--config", record.config_path, "Service config naming the DDS domain and profile")
      ->required()
      ->check(CLI::ExistingFile);
  record_cmd->add_option("--seconds", record.seconds, "Stop after this many seconds")->check(CLI::NonNegativeNumber);
  record_cmd->add_option("-o,--output", record.output, "Capture file to write")->required();
  record_cmd->add_flag("--json", record.json, "Print one JSON document on stdout");

  ReplayCommandOptions replay;
  CLI::App* replay_cmd =
      app.add_subcommand("replay", "Republish a capture with its recorded timing and QoS profiles; Ctrl-C stops.");
  replay_cmd->add_option("capture", replay.input, "Capture file (pilesafe record)")
      ->required()
      ->check(CLI::ExistingFile);
  replay_cmd->add_option("--config", replay.config_path, "Service config naming the DDS domain and profile")
      ->required()
      ->check(CLI::ExistingFile);
  replay_cmd->add_option("--rate", replay.replay.rate, "Speed factor (2: twice as fast; 0: as fast as possible)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  replay_cmd->add_flag("--loop", replay.replay.loop, "Start again at the end");
  replay_cmd->add_flag("--paused", replay.replay.paused,
                       "Start paused: space or SIGUSR1 pauses and resumes, n or SIGUSR2 publishes the next sample");
  replay_cmd->add_option("--start-offset", replay.replay.start_offset_s, "Skip this many seconds of the beginning")
      ->check(CLI::NonNegativeNumber);
  replay_cmd->add_option("--topics", replay.replay.topics, "Only these topics");
  replay_cmd->add_flag("--salvage", replay.salvage, "Replay what precedes a corrupt or truncated record");

  CLI::App* capture_cmd = app.add_subcommand("capture", "Inspect capture files.");
  capture_cmd->require_subcommand(1);
  CaptureInfoOptions capture_info;
  CLI::App* capture_info_cmd =
      capture_cmd->add_subcommand("info", "Topics, types, sample counts and duration of a capture.");
  capture_info_cmd->add_option("capture", capture_info.input, "Capture file")->required()->check(CLI::ExistingFile);
  capture_info_cmd->add_flag("--salvage", capture_info.salvage, "Report what precedes a corrupt or truncated record");
  capture_info_cmd->add_flag("--json", capture_info.json, "Print one JSON document on stdout");

  CLI::App* eval_cmd = app.add_subcommand("eval", "The thesis' evaluations on generated data.");
  eval_cmd->require_subcommand(1);
  EvalSupportOptions eval_support;
  CLI::App* eval_support_cmd = eval_cmd->add_subcommand(
      "support", "Support analysis against Bullet: precision and recall of would_move, dangerous errors, baselines.");
  eval_support_cmd->add_option("--kinds", eval_support.kinds, "Kinds of pile")
      ->check(CLI::IsMember(kPileKinds))
      ->capture_default_str();
  eval_support_cmd->add_option("--sizes", eval_support.sizes, "Objects per pile")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  eval_support_cmd->add_option("--piles", eval_support.piles, "Piles per kind and size, seeds SEED + 1000 p")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  eval_support_cmd
      ->add_option("--max-removals", eval_support.max_removals,
                   "Removals tried per pile; a pile with more movable objects has this many sampled")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  eval_support_cmd->add_option("--seed", eval_support.seed, "First seed")->capture_default_str();
  eval_support_cmd
      ->add_option("--joint-hops", eval_support.joint_hops,
                   "Joint equilibrium of each object with its neighbours up to K contacts away (0: each alone)")
      ->check(CLI::Range(0, 10))
      ->capture_default_str();
  eval_support_cmd
      ->add_option(
          "--friction-margin", eval_support.friction_margin,
          "After a removal, an object must rest with this fraction of friction_max if it could before (1: none)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  eval_support_cmd
      ->add_option("--steep-normal-only", eval_support.steep_normal_only,
                   "After a removal, contacts with |n_z| below this carry normal force only for an object that could "
                   "rest that way before (0: no such rule)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  eval_support_cmd->add_flag("--bounded-outside-pushes", eval_support.bound_outside_pushes,
                             "In a joint equilibrium, movable objects outside the neighbourhood push no harder than "
                             "the weight they and the objects above them have (default: without bound, as if held)");
  eval_support_cmd->add_flag(
      "--unpressed-rest,!--no-unpressed-rest", eval_support.unpressed_rest,
      "After a removal, an object must rest without pushes from movable objects above it if it could "
      "before (default: on)");
  eval_support_cmd->add_flag(
      "--level-steep-pushes,!--no-level-steep-pushes", eval_support.level_steep_pushes,
      "Where the steep rule makes a contact normal-only, its push is horizontal: it carries no weight "
      "(default: on)");
  eval_support_cmd->add_flag("--wall-friction", eval_support.wall_friction,
                             "Contacts with static objects (the container's walls) carry friction on vertical "
                             "planes too, where the design's statics gives normal force only (default: off)");
  eval_support_cmd->add_flag("--analysis-only", eval_support.analysis_only,
                             "Thesis Table 5.4 instead: contacts by type, ACT, SUPP, GET and SET times; no physics");
  eval_support_cmd->add_flag("--trace", eval_support.trace,
                             "Describe every dangerous case on stderr: what moved, how far and when, and its contacts");
  eval_support_cmd->add_flag("--json", eval_support.json, "Print one JSON document on stdout");

  EvalDecideOptions eval_decide;
  CLI::App* eval_decide_cmd = eval_cmd->add_subcommand(
      "decide",
      "Thesis 5.5.4: the ICSO decision of each classifier against random and highest-centroid choices on held-apart "
      "test piles: MSE of the chosen cost, classifier success and BER, Bullet's verdict on each choice.");
  eval_decide_cmd->add_option("--models", eval_decide.models, "Model files to compare")
      ->required()
      ->check(CLI::ExistingFile);
  eval_decide_cmd->add_option("--kinds", eval_decide.kinds, "Kinds of pile")
      ->check(CLI::IsMember(kPileKinds))
      ->capture_default_str();
  eval_decide_cmd->add_option("--piles", eval_decide.piles, "Test piles per kind")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  eval_decide_cmd->add_option("--objects", eval_decide.objects, "Objects per pile")
      ->check(CLI::Range(2, 100))
      ->capture_default_str();
  eval_decide_cmd->add_option("--detect", eval_decide.detected, "Objects detected per pile (m)")
      ->check(CLI::Range(2, 10))
      ->capture_default_str();
  eval_decide_cmd->add_option("--seed", eval_decide.seed, "First test pile seed (keep apart from the training seeds)")
      ->capture_default_str();
  eval_decide_cmd->add_option("--jobs", eval_decide.jobs, "Threads")
      ->check(CLI::Range(1, 64))
      ->default_val(std::max(1u, std::thread::hardware_concurrency()));
  eval_decide_cmd->add_flag("!--no-oracle", eval_decide.oracle, "Skip the Bullet check of each choice");
  eval_decide_cmd->add_option("--plots", eval_decide.plots, "Folder for gnuplot data and script (Figs. 5.17-5.19)");
  eval_decide_cmd->add_flag("--json", eval_decide.json, "Print one JSON document on stdout");

  EvalRefineOptions eval_refine;
  CLI::App* eval_refine_cmd = eval_cmd->add_subcommand(
      "refine", "Both refinement searches on generated noisy piles: success, time, nodes, PER (thesis 4.3).");
  eval_refine_cmd->add_option("--sizes", eval_refine.sizes, "Objects per pile")->capture_default_str();
  eval_refine_cmd->add_option("--piles", eval_refine.piles, "Piles per size")->capture_default_str();
  eval_refine_cmd->add_option("--kind", eval_refine.kind, "Kind of pile")
      ->check(CLI::IsMember(kPileKinds))
      ->capture_default_str();
  eval_refine_cmd->add_option("--noise-t", eval_refine.noise_t, "σ of positions, metres")->capture_default_str();
  eval_refine_cmd->add_option("--noise-r-deg", eval_refine.noise_r_deg, "σ of angles, degrees")->capture_default_str();
  eval_refine_cmd->add_option("--seed", eval_refine.seed, "First seed")->capture_default_str();
  AddSearchOptions(eval_refine_cmd, &eval_refine.actions, &eval_refine.heuristic_weight);
  eval_refine_cmd->add_flag("--floor-only", eval_refine.floor_only,
                            "Refine without the container's walls and ceiling (the floor stays): the same piles, "
                            "nothing at their sides");
  eval_refine_cmd->add_option("--plots", eval_refine.plots,
                              "Folder for gnuplot data and script: PER and time against N and initial overlaps "
                              "(Figs. 4.6-4.7)");
  eval_refine_cmd->add_flag("--json", eval_refine.json, "Print one JSON document on stdout");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    if (*overlaps_cmd) return RunOverlaps(overlaps);
    if (*support_cmd) return RunSupport(support);
    if (*decide_cmd) return RunDecide(decide);
    if (*oracle_cmd) return RunOracle(oracle);
    if (*scan_cmd) return RunScan(scan);
    if (*dataset_cmd) return RunDataset(dataset);
    if (*record_cmd) return RunRecord(record);
    if (*replay_cmd) return RunReplay(replay);
    if (*capture_info_cmd) return RunCaptureInfo(capture_info);
    if (*train_cmd) return RunTrain(train);
    if (*unload_cmd) {
      unload.loop.seed = unload.cell.seed;
      return RunUnload(unload);
    }
    if (*cell_cmd) {
      cell.unload.loop.seed = cell.unload.cell.seed;
      return RunCell(cell);
    }
    if (*generate_cmd) return RunGenerate(generate);
    if (*refine_cmd) return RunRefine(refine);
    if (*eval_support_cmd) return RunEvalSupport(eval_support);
    if (*eval_refine_cmd) return RunEvalRefine(eval_refine);
    if (*eval_decide_cmd) return RunEvalDecide(eval_decide);
  } catch (const pilesafe::InputError& e) {
    fmt::print(stderr, "pilesafe: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "pilesafe: internal error: {}\n", e.what());
    return kExitInternal;
  }
  return kExitInternal;
}
