#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/pipeline/pipeline.h"
#include "core/sim/simulated_cell.h"
#include "core/support/support_analyzer.h"
#include "services/capture/capture.h"
#include "tools/pilesafe/command.h"
#include "tools/pilesafe/unload_loop.h"

// One function per `pilesafe` subcommand. Each returns the process exit code and throws
// InputError for bad input (main maps it to exit code 2). Each subcommand's file also
// returns its Command (its arguments and its run), which main.cc lists.
namespace pilesafe::cli {

/// The commands of main.cc's table, in the order `pilesafe --help` lists them.
Command OverlapsCommand();
Command SupportCommand();
Command DecideCommand();
Command OracleCommand();
Command UnloadCommand();
Command CellCommand();
Command ScanCommand();
Command RefineCommand();
Command GenerateCommand();
Command DatasetCommand();
Command TrainCommand();
Command RecordCommand();
Command SoakCommand();
Command ReplayCommand();
Command CaptureInfoCommand();
Command CaptureExportCommand();
Command HealthCommand();
Command WatchCommand();
Command PublishCommand();
Command WebCommand();
Command EvalSupportCommand();
Command EvalDecideCommand();
Command EvalRefineCommand();
Command EvalNoiseCommand();
Command DetectCommand();
Command EvalDetectCommand();

inline const std::string kJsonHelp = "Print one JSON document on stdout";

/// Threads for the parallel commands by default: every core.
int DefaultJobs();

/// The kinds of generated pile (PileOptions::kind), for defaults and option checks.
inline const std::vector<std::string> kPileKinds = {"box", "cylinder", "barrel", "mix"};
/// With piles of the thesis' cartons and tires, for the detector's evaluation.
inline const std::vector<std::string> kAllPileKinds = {"box", "cylinder", "barrel", "carton", "tire", "mix"};

struct OverlapsOptions {
  std::string scene_path;
  double tolerance = 1e-9;  // metres
  bool json = false;
};
int RunOverlaps(const OverlapsOptions& options);

struct SceneOptions {
  std::string scene_path;
  bool json = false;
};
/// Contacts, ACT and direct SUPP of a complete scene.
int RunSupport(const SceneOptions& options);
/// The positional scene file and --json.
void DeclareSceneOptions(Arguments& args, SceneOptions* options, const std::string& scene_help);
struct DecideOptions : SceneOptions {
  std::string model;  ///< support classifier; empty: the shipped default (ICSO scenes only)
  double p_safe_min = DecisionSettings::kDefaultPSafeMin;  ///< safe: p_safe at least this
  int samples_min = 16;                                    ///< CsoSettings::samples_min
  bool no_wall_friction = false;
};
/// The ranking of safe-to-remove objects: CSO for a complete scene without --model, ICSO
/// (classifier, possible worlds) otherwise.
int RunDecide(const DecideOptions& options);
struct RefineCommandOptions {
  std::string scene_path;
  std::string algorithm = "astar";  // astar or dls
  int max_nodes = 5000;
  int max_depth = 1000;
  double max_seconds = 0.0;        // 0: unbounded
  int max_memory_mb = 0;           // 0: unbounded
  std::string actions = "escape";  // escape, deepest, or every (the thesis)
  double heuristic_weight = 10.0;  // A*: f = g + w·h (thesis: 1)
  bool translations = false;       // the search even with covariances (RefineStageOptions)
  std::string output;
  bool json = false;
};
/// Resolves inter-penetrations by minimum translations (thesis chapter 4).
int RunRefine(const RefineCommandOptions& options);
/// The refinement search's --actions and --heuristic-weight (refine, eval refine).
void DeclareSearchOptions(Arguments& args, std::string* actions, double* heuristic_weight);
/// --config, a required service config naming the DDS domain and profile (the DDS commands).
void DeclareServiceConfigOption(Arguments& args, std::string* config_path);
/// --seconds, how long to run (0: until Ctrl-C).
void DeclareSecondsOption(Arguments& args, double* seconds);
/// --shard I/N and --merge of an evaluation whose work unit is `unit`, and whose shard reports
/// are written by `written_by` (--json or -o).
void DeclareShardOptions(Arguments& args, std::string* shard, std::vector<std::string>* merge, const std::string& unit,
                         const std::string& written_by);

struct GenerateOptions {
  std::string kind = "mix";
  int objects = 10;
  std::uint64_t seed = 1;
  double noise_t = 0.0;       // metres
  double noise_r_deg = 0.0;   // degrees
  int detect = 0;             // > 0: keep this many objects of the visible layer (incomplete)
  int count = 1;              // > 1: this many piles, seeds seed…seed+count−1, into the folder `output`
  int jobs = 2;               // threads for count > 1
  std::string shard = "0/1";  // with count > 1: only the piles k (seed + k) of this shard (ParseShard)
  std::string output;
  bool json = false;
};
/// A physics-settled pile in the container, written as a scene file.
int RunGenerate(const GenerateOptions& options);

struct EvalSupportOptions {
  std::vector<std::string> kinds = kPileKinds;
  std::vector<int> sizes = {10, 25, 50, 100};
  /// 4 piles a kind and size: the default protocol (16 rows, 1,120 removals) must finish
  /// within 45 min on the 2-core machine: it took 39.5 min, and 5 piles 47 (docs/evaluation/support.md).
  int piles = 4;
  int max_removals = 20;  ///< removals tried per pile above this many objects are sampled
  std::uint64_t seed = 1;
  bool analysis_only = false;                                     ///< thesis Table 5.4: counts and times, no physics
  int joint_hops = SupportOptions{}.joint_hops;                   ///< the cascade's joint equilibrium (SupportOptions)
  double friction_margin = SupportOptions{}.friction_margin;      ///< the cascade's friction margin
  double steep_normal_only = SupportOptions{}.steep_normal_only;  ///< the cascade's steep-contact rule
  bool bound_outside_pushes = SupportOptions{}.bound_outside_pushes;  ///< the joint equilibria's bounds
  bool unpressed_rest = SupportOptions{}.unpressed_rest;              ///< the cascade's rule on pushes from above
  bool level_steep_pushes = SupportOptions{}.level_steep_pushes;      ///< the steep rule's pushes horizontal
  bool wall_friction = SupportOptions{}.wall_friction;                ///< friction on static objects' vertical planes
  bool trace = false;                                                 ///< describe every dangerous case on stderr
  bool second_judge = false;       ///< MuJoCo judges the same removals: pilesafe's calls scored by it and by both
  std::string shard = "0/1";       ///< this run's units of the protocol (Shard)
  std::vector<std::string> merge;  ///< shard reports to merge instead of running
  bool json = false;
};
/// The support analysis against the Bullet removal oracle on generated piles.
int RunEvalSupport(const EvalSupportOptions& options);

struct EvalRefineOptions {
  std::vector<int> sizes = {10, 20, 30, 40, 50};
  int piles = 40;
  std::string kind = "mix";
  double noise_t = 0.05;     // metres
  double noise_r_deg = 5.0;  // degrees
  std::uint64_t seed = 1;
  std::string actions = "escape";  // escape, deepest, or every (the thesis); RefineOptions::Actions
  double heuristic_weight = 10.0;  // A*: f = g + w·h (thesis: 1)
  bool floor_only = false;         // drop the container's walls and ceiling before refining
  std::string plots;               // folder for gnuplot data and script (Figs. 4.6–4.7); empty: none
  std::string shard = "0/1";       // this run's units of the protocol (Shard)
  std::vector<std::string> merge;  // shard reports to merge instead of running
  bool json = false;
};
/// Thesis §4.3: both searches on generated noisy piles.
int RunEvalRefine(const EvalRefineOptions& options);

struct EvalDecideOptions {
  std::vector<std::string> models;  ///< classifiers to compare (pilesafe train)
  std::vector<std::string> kinds = kPileKinds;
  int piles = 100;               ///< test piles per kind
  int objects = 20;              ///< per pile
  int detected = 5;              ///< m
  std::uint64_t seed = 1000001;  ///< test piles' first seed, apart from the training seeds
  int jobs = 2;
  bool oracle = true;              ///< also ask Bullet whether each chosen object moves anything
  std::string plots;               ///< folder for gnuplot data and scripts; empty: none
  std::string shard = "0/1";       ///< this run's units of the protocol (Shard)
  std::vector<std::string> merge;  ///< shard reports to merge instead of running
  bool json = false;
};
/// Thesis §5.5.4: ICSO decision makers against random and highest-centroid on test piles.
int RunEvalDecide(const EvalDecideOptions& options);

struct UnloadCommandOptions {
  std::string scene_path;
  /// Where detections come from: "truth" (true poses), "noisy" (true poses with the cell's
  /// noise, σ² in each pose_covariance) or "clouds" (the detector; refused until it exists).
  std::string detections = "truth";
  CellOptions cell;
  std::string model;              ///< ICSO classifier for incomplete detections; empty: the shipped default
  std::string refine = "settle";  ///< "settle" (search, then settle within bounds) or "translations" (thesis)
  CsoSettings cso{.samples_min = 16};
  double sample_budget_s = 0.0;
  bool no_wall_friction = false;
  bool oracle = false;  ///< Bullet tries every candidate at every scan (OracleCandidates)
  UnloadOptions loop;
  bool json = false;
};
/// Offline closed loop without DDS: decide, remove in Bullet, settle, rescan, until empty.
int RunUnload(const UnloadCommandOptions& options);
/// One scan decided by the pipeline's stages in this process (no DDS), timed.
std::optional<ScanDecision> DecideDirectly(const Scene& detection, std::uint64_t scan_id,
                                           const RefineStageOptions& refine, const IcsoInputs& icso, CsoSettings cso);
/// The options unload and cell share.
void DeclareUnloadOptions(Arguments& args, UnloadCommandOptions* options);
/// Checks --detections against the noise options and completes the loop's options.
/// @throws InputError for noise with truth or clouds, noisy without noise, or clouds with a
/// simulated detector (--detect, --miss-rate).
void ResolveDetections(UnloadCommandOptions& options);
/// pilesafe's detector with the default catalogue and container, as the simulated cell's
/// detector (--detections clouds).
std::function<std::vector<CloudDetection>(const RangeScan&, const Pose&)> CloudDetector();

struct CellCommandOptions {
  UnloadCommandOptions unload;
  std::string config_path;    ///< service config whose "dds" section says where pilesafed runs
  double timeout_s = 30.0;    ///< per scan, and for finding the services
  bool publish_cloud = true;  ///< a simulated Kinect cloud on rt/pilesafe/kinect/points per scan
};
/// The same loop over DDS against running pilesafe services (pilesafed).
int RunCell(const CellCommandOptions& options);

struct ScanOptions {
  std::string scene_path;
  std::string sensor = "kinect";
  std::vector<double> pose;  ///< x y z (m) roll pitch yaw (deg); empty: the default mounting
  std::uint64_t seed = 1;
  std::string output;
  bool json = false;
};
/// A simulated scan of a scene, written as a PCD file (points in the sensor frame).
int RunScan(const ScanOptions& options);

struct DetectOptions {
  std::string cloud_path;
  std::string container_path;       ///< empty: Container::Walls()
  std::string catalogue_path;       ///< empty: the thesis' carton and tire
  std::string sensor = "kinect";    ///< for the range-noise model
  std::string method = "pilesafe";  ///< or "fpfh-ndt", the thesis' FPFH-NDT-PE
  std::string output;
  bool json = false;
};

struct EvalDetectOptions {
  std::vector<std::string> kinds = {"carton", "tire", "box", "mix"};
  int piles = 2;  ///< per kind
  int objects = 20;
  std::uint64_t seed = 501;
  std::vector<std::string> sensors = {"kinect", "sr4000", "fotonic", "sick_lms200"};
  std::vector<double> distances = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  std::string catalogue_path;
  /// "pilesafe" and "fpfh-ndt"; fpfh-ndt runs only on piles whose objects are all catalogue shapes
  std::vector<std::string> methods = {"pilesafe", "fpfh-ndt"};
  double max_translation = 0.02;  ///< metres
  double max_rotation_deg = 5.0;
  int jobs = 2;
  std::string shard = "0/1";       ///< this run's units of the protocol (Shard)
  std::vector<std::string> merge;  ///< shard reports to merge instead of running
  std::string plots;               ///< folder for the gnuplot data and script
  std::string output;
};

struct OracleCommandOptions : SceneOptions {
  double seconds = OracleOptions{}.seconds;  ///< simulated after each removal (and with none)
  std::string engine = "bullet";             ///< "bullet", "mujoco" or "both"
};
/// Physics' answer (Bullet's, MuJoCo's or both) to what moves when each movable object is removed.
int RunOracle(const OracleCommandOptions& options);

struct DatasetOptions {
  std::vector<std::string> kinds = kPileKinds;
  int piles = 200;         ///< per kind
  int objects = 20;        ///< per pile
  int detected = 5;        ///< m, objects per incomplete detection
  int subsets = 10;        ///< detections drawn per pile
  std::uint64_t seed = 1;  ///< piles use seeds seed … seed + piles − 1
  int jobs = 2;
  std::string shard = "0/1";  ///< only the piles k (seed + k) of this shard (ParseShard), of every kind
  double sigma = 0.05, offset = 0.3, cutoff = 4.0;  ///< feature parameters (metres, σ units)
  std::string output;                               ///< folder: <kind>.csv per kind and dataset.json
  bool json = false;
};
/// Labelled pairs for the ICSO classifier from generated piles and simulated Kinect scans.
int RunDataset(const DatasetOptions& options);

struct TrainOptions {
  std::vector<std::string> inputs;  ///< pair files of `pilesafe dataset`
  std::string classifier = "random_forest";
  int trees = 200;
  int max_depth = 10;
  int folds = 5;       ///< cross-validation folds (grouped by pile); < 2: none
  int max_train = -1;  ///< pairs a model is trained on, subsampled; −1: all (8000 for the SVM)
  bool learning_curve = false;
  std::uint64_t seed = 1;
  std::string output;  ///< model file
  bool json = false;
};
/// Trains a support classifier, cross-validates it, writes the model file.
int RunTrain(const TrainOptions& options);

struct RecordOptions {
  std::vector<std::string> topics;  ///< empty: every pilesafe topic
  std::string config_path;          ///< service config naming the DDS domain and profile
  double seconds = 0.0;             ///< > 0: stop after this long; else at SIGINT/SIGTERM
  std::string output;
  std::string format = "capture";  ///< "capture", or "mcap": a capture beside it, exported when recording ends
  bool json = false;
};
/// Records topics as raw bytes into a capture file (or an MCAP file).
int RunRecord(const RecordOptions& options);

struct SoakOptions {
  std::string config_path;
  double minutes = 15.0;
  double interval_s = 60.0;
  double cloud_hz = 30.0;
  std::string scene;      ///< empty: 20 boxes in columns
  std::string pilesafed;  ///< empty: beside this program
  bool json = false;
};
/// Runs pilesafed for a long time under load and reports its memory and latency; exit 1 when a
/// decision was missed or stale or pilesafed did not stop cleanly.
int RunSoak(const SoakOptions& options);

struct ReplayCommandOptions {
  std::string input;
  std::string config_path;
  services::ReplayOptions replay;
  bool salvage = false;
};
/// Republishes a capture with its recorded timing.
int RunReplay(const ReplayCommandOptions& options);

struct CaptureInfoOptions {
  std::string input;
  bool salvage = false;
  bool json = false;
};
/// Topics, counts, duration and types of a capture.
int RunCaptureInfo(const CaptureInfoOptions& options);

struct CaptureExportOptions {
  std::string input;
  std::string output;
  bool mcap = false;
  bool salvage = false;
  bool json = false;
};
/// A capture as an MCAP file of the ros2 profile (Foxglove, rosbag2).
int RunCaptureExport(const CaptureExportOptions& options);

}  // namespace pilesafe::cli
