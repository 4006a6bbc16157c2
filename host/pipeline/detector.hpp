#pragma once
// The detector a robot's code calls: Detector det(config, geometry);
// FrameResult r = det.process(frame). No file I/O, no global state.
//
// Per frame (paper Fig. 1): edges of both views -> tracking of the last
// frame's edges onto the new ones (LM with the motion prior) -> propagation of
// their inverse depths -> stereo search in [u - 2 sigma_u, u + 2 sigma_u]
// (the whole row for a new edge) fused by EKF -> labelling -> alarms.
#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "host/estimation/edge_threshold.hpp"
#include "host/estimation/gyro_bias.hpp"
#include "host/estimation/motion_prior.hpp"
#include "host/estimation/tracker.hpp"
#include "host/loop_threads.hpp"
#include "host/pipeline/backends.hpp"
#include "host/pipeline/labelling.hpp"
#include "host/pipeline/sonar_alarm.hpp"
#include "host/pipeline/stereo_match.hpp"
#include "host/pipeline/vision_check.hpp"

namespace thinobs {

enum class Mode { stereo, mono };

// Mono's values of the parameters that stereo takes from DetectorConfig and
// its sections (the configuration's `mono` section): one camera's depths
// build up from parallax frame by frame, and the odometry is its only scale.
struct MonoParams {
  double initial_rho = 0.5, initial_sigma = 1.0;  // a new edge's prior [1/m], fused with its first observation
  // Only edges whose inverse-depth sigma [1/m] is below this carry the pose
  // (0: none, the odometry is the motion), and their term counts as this
  // many independent matches (tracker.effective_edges in stereo): under forward
  // motion one camera's depths stay vague, so the odometry carries the
  // translation; the edges correct the rotation over the 10-frame window,
  // which the gyro's bias shifts by a pixel (with 1, obstacles near the image
  // centre were lost; with 30, vague depths dragged the scale).
  double track_sigma = 0.05;
  int effective_edges = 10;
  // Odometry's translation noise [m], along the step as across it
  // (tracker.prior_*_sigma). It is mono's only scale: loosened as stereo's
  // is, the vague depths dragged it.
  double translation_sigma = 0.002;
  int temporal_frames = 10;       // the temporal search looks this many frames back
  int temporal_long_frames = 10;  // DetectorConfig::temporal_long_frames
  // DetectorConfig::temporal_max_listed. Its depths come from that search
  // alone, and a striped floor seen 10 frames back matched at several places:
  // their mean (floor edges 2 m ahead put at 0.5 m) became obstacles that
  // stayed while the robot stood or backed up (docs/DETECTOR.md).
  int temporal_max_listed = 16;
  // labels.depth_sigma_th [m]. One camera's depths err more (obstacle median
  // error 16 px against stereo's 1.3), so it asks for more certainty.
  double depth_sigma_th = 0.05;
  // labels.t_th. Its depth grows from parallax frame by frame: one frame
  // sooner raised its false alarms.
  int t_th = 2;
  // labels.alarm_edges. Fewer of its edges pass those two, on an obstacle as
  // on a wrong patch: at stereo's 60, a fast blurred catenary was never alarmed.
  int alarm_edges = 30;
};

struct DetectorConfig {
  // REBVO keeps 12,000-16,000 at 640x480; twice that reaches the thin
  // structures that texture elsewhere would leave under the threshold
  // (docs/DETECTOR.md step 1).
  DetectorConfig() { threshold.target_edges = 24000; }
  Mode mode = Mode::stereo;
  std::string backend = "simd";  // simd (the CPU default), ref (the reference, for reading) or opencl
  std::string opencl_device;     // the OpenCL device (kernels/device.hpp); empty: the default one
  EdgeParams edges;
  ThresholdControl threshold;           // its target_edges is per 640x480 and scaled with the image area
  SearchParams search;
  TrackerParams tracker;
  LabelParams labels;
  // m: the nearest depth the stereo search looks at (0: the volume's near
  // end, z_min). A new edge searches its row from disparity 0 to B f / this;
  // an edge with a depth around it, within the same bounds.
  double stereo_min_depth_m = 0;
  // m: a stereo rig's baseline must lie within these (rig_problem). Outside,
  // the calibration is most likely in millimetres, and every depth is off by
  // as much. A rig wider or narrower than these sets its own.
  double min_baseline_m = 0.01, max_baseline_m = 2.0;
  double stereo_sigma_px = 0.5;          // disparity noise of one clean stereo match [px]
  // Stereo: for a steep edge (its normal within 45 degrees of the row) the
  // candidates of the rows this many above and below count too (a pixel of
  // vertical calibration error, its crossing pixel on the next row in the
  // other view), each placed where its edge crosses the edge's own row.
  int stereo_row_band = 1;
  // Stereo: up to this many candidates a search are compared by the views'
  // grey levels (StereoMatchParams); a search with more keeps their spread.
  int stereo_max_listed = 32;
  StereoMatchParams stereo_match;
  double propagate_match_px = 1.5;       // a propagated edge takes the new edge within this distance
  // m: a frame counts toward its edges' t (labels.t_th) only when the camera
  // moved this far since the last: from one place the same view repeats the
  // same stereo error, and a robot standing still saw wrong matches of a
  // repeated texture confirmed frame after frame.
  double count_min_step_m = 0.002;
  double process_sigma = 0.01;           // [1/m] per frame, what the motion model leaves out
  MonoParams mono;  // mono's own values of the parameters above that differ by mode
  // Stereo: the temporal search looks this many frames back (the paper: 1).
  // Edges along the baseline get their depth from it alone, and forward
  // motion gives them little parallax per frame; 4 frames at 20 Hz are 0.2 s
  // (more frames add drift, fewer lose cables).
  int temporal_frames = 4;
  // ... and twice, four times as far, up to this many frames, for the edges
  // whose flow across themselves at the shorter baseline is under
  // temporal_min_flow px per 1/m of inverse depth (near the focus of
  // expansion; a horizontal cable near the camera's height): 8, one longer
  // baseline (docs/DETECTOR.md step 5).
  int temporal_long_frames = 8;
  double temporal_min_flow = 4;
  // > 0: the temporal candidates are listed, up to this many; at several
  // places (stereo_places: a repeated texture along the segment) they
  // measure nothing, as in the stereo search, and more than listed are
  // ambiguous. 0: their mean and spread are the measurement. Stereo keeps 0:
  // its new edges come from the right view, and listing gained on the
  // standard set what it lost on the validation set.
  int temporal_max_listed = 0;
  // [1/m]: the depths the temporal search looks over for a new edge (20 m to
  // 0.25 m); a stereo edge with a depth follows it as near as max_rho.
  double min_rho = 0.05, max_rho = 4.0;
  double temporal_sigma_px = 0.5;        // position noise of one clean temporal match [px]
  double min_parallax_px = 1.0;          // a shorter epipolar segment tells nothing
  double track_sigma_px = 2.0;           // only edges whose disparity sigma is below this carry the pose
  int track_min_frames = 2;              // stereo: edges matched in this many frames carry it first (the rest fill in)
  double output_sigma_px = 8.0;          // results carry only edges whose disparity sigma is below this
  double min_aperture_cos = 0.3;         // a match's variance grows as 1/cos^2 of the angle between the
                                         // edge normal and the search line, up to 1/min_aperture_cos^2
  double stereo_min_aperture_cos = 0.3;  // the same for the stereo search
  VisionCheckParams vision;              // when a frame is flagged blind (FrameResult::blind)
  StreamParams stream;                   // samples pushed as they arrive (StreamingDetector)
  Volume volume = ground_robot_volume();
};

// Why stereo cannot run on this geometry with this configuration (no
// baseline, or one outside [min_baseline_m, max_baseline_m]); nullopt when it can.
std::optional<std::string> rig_problem(const DetectorConfig& config, const RectifiedGeometry& geometry);

struct StereoInput {
  Timestamp t = 0;
  cv::Mat1b left, right;               // rectified grey; right empty in mono mode
  // From odometry / IMU (MotionPriorSource), since the last frame used
  // (FrameResult::used); what it lacks: constant velocity.
  std::optional<MotionPrior> prior;
  std::vector<SonarReading> sonar;     // readings since the last frame
};

struct DetectedEdge {
  int x = 0, y = 0;           // pixel
  float sx = 0, sy = 0;       // subpixel position (EdgePixel)
  float gx = 0, gy = 0;
  double rho = 0, sigma = 0;  // inverse depth and its standard deviation; rho 0 = none yet
  int frames = 0;             // t: frames it was matched in
  bool obstacle = false;
};

struct StageTimes {
  double edges = 0, distance = 0, tracking = 0, mapping = 0, temporal = 0, stereo = 0, labelling = 0, total = 0;  // ms
};

// What the stereo search gave each edge, a count per outcome: where the
// depths are lost (no candidate, too many to compare, none alike, alike at
// several places), told apart for new edges (their whole row searched) and
// propagated ones (their 2-sigma interval).
struct StereoOutcomes {
  int no_candidate = 0;  // no candidate passed the checks (or only at disparity 0)
  int over_listed = 0;   // more candidates than listed (mapping.stereo_max_listed): not compared
  int unlike = 0;        // none alike enough by the views' grey levels (stereo_match.min_correlation)
  int ambiguous = 0;     // alike at several places (stereo_match.same_place_px): no measurement
  int measured = 0;      // a measurement, fused
  int total() const { return no_candidate + over_listed + unlike + ambiguous + measured; }
  StereoOutcomes& operator+=(const StereoOutcomes& o) {
    no_candidate += o.no_candidate, over_listed += o.over_listed, unlike += o.unlike, ambiguous += o.ambiguous,
        measured += o.measured;
    return *this;
  }
};

struct FrameResult {
  Timestamp t = 0;
  std::vector<DetectedEdge> edges;
  int obstacle_edges = 0;
  double nearest_obstacle_m = kNaN;
  bool vision_alarm = false, sonar_alarm = false, alarm = false;
  bool tracking_lost = false;
  // The tracked step disagreed with the odometry's (TrackerParams::prior_disagreement).
  // Only a flag: the two cannot tell which of them failed, and with wheels
  // that slipped the tracked step is the better one (docs/DETECTOR.md, "Frames that cannot support detection").
  bool tracking_unreliable = false;
  // Whether the frame could support detection (host/pipeline/vision_check.hpp). A
  // frozen frame is not used at all: no edges, only the sonars' alarm, and the
  // next frame's prior runs from the last frame used (StereoInput::prior).
  Blindness blind = Blindness::none;
  bool used() const { return blind != Blindness::frozen; }
  StereoOutcomes stereo_new, stereo_propagated;  // stereo mode; each edge of the frame in one of them
  Eigen::Isometry3d T_new_previous = Eigen::Isometry3d::Identity();
  StageTimes ms;
};

class Detector {
 public:
  // report: where a backend that falls back says why (make_backend).
  Detector(const DetectorConfig& config, const RectifiedGeometry& geometry,
           const std::optional<SonarRing>& sonar_ring = std::nullopt, const Reporter& report = {});
  FrameResult process(const StereoInput& frame);
  // The same into `out`, whose buffers (its edge list) are reused: a robot's
  // loop that passes the same FrameResult each frame allocates nothing on the
  // hot path once the first frames are done (docs/PERFORMANCE.md).
  void process(const StereoInput& frame, FrameResult& out);
  const DetectorConfig& config() const { return config_; }
  // The backend it runs on: the one asked for, or simd when OpenCL was asked
  // for and is not available (make_backend).
  const Backend& backend() const { return *backend_; }

 private:
  // What differs between stereo and mono, resolved once at construction.
  struct ModeParams {
    TrackerParams tracker;        // mono: its effective edges and translation noise
    LabelParams labels;           // mono: its depth_sigma_th and t_th
    double track_max_sigma = 0;   // [1/m] edges less certain than this do not carry the pose
    int track_min_frames = 0;     // edges matched in this many frames carry it first
    double untracked_sigma = 0;   // [m] the step's translation noise when tracking gave none
    int temporal_frames = 1, temporal_long_frames = 1, temporal_max_listed = 0;
    int alarm_edges = 1;          // labels.alarm_edges at this image size
    InverseDepth new_edge_prior;  // what a new edge's first temporal match is fused with (rho 0: none)
  };
  static ModeParams mode_params(const DetectorConfig& config, const RectifiedGeometry& geometry);
  // The frame's step from the previous one, as tracking knew it.
  struct Step {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // p_new = T p_previous
    Eigen::Matrix3d translation_covariance, rotation_covariance;  // m^2 (the new axes), rad^2
    bool propagate = false;  // the previous depths move to the new edges
  };
  // The steps of process(), in order.
  bool skip_frozen(const StereoInput& frame, FrameResult& r);
  void extract_edges(const StereoInput& frame, FrameResult& r);
  void start_depths(std::vector<DetectedEdge>& edges);
  Step track_step(const StereoInput& frame, FrameResult& r);
  void select_tracked_edges();
  void propagate_depths(const Eigen::Isometry3d& T, std::vector<DetectedEdge>& edges, std::vector<InverseDepth>& state);
  void land_previous_edges(const Eigen::Isometry3d& T, const std::vector<DetectedEdge>& edges);
  void make_baselines(const Step& step, const Eigen::Isometry3d& T_new_start);
  void stereo_step(const StereoInput& frame, std::vector<DetectedEdge>& edges, FrameResult& r);
  void finish_depths(std::vector<DetectedEdge>& edges) const;
  void label_and_alarm(const StereoInput& frame, std::vector<DetectedEdge>& edges, FrameResult& r);
  bool sonar_alarm(const StereoInput& frame);  // the frame's readings added
  void remember(const StereoInput& frame, const std::vector<DetectedEdge>& edges, const Eigen::Isometry3d& T_new_start,
                const Step& step);

  void stereo_update(const cv::Mat1b& left_image, const cv::Mat1b& right_image, const EdgeMap& right,
                     std::vector<DetectedEdge>& edges, std::vector<InverseDepth>& state, FrameResult& r);
  // An earlier frame the temporal search looks into: T (earlier <- new), and
  // the covariance of its translation's length (m^2, the earlier frame's axes).
  struct PastFrame;
  struct Baseline {
    PastFrame* earlier = nullptr;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    Eigen::Matrix3d length_covariance = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d rotation_covariance = Eigen::Matrix3d::Zero();  // rad^2
  };
  // translation_covariance: of T_new_earlier's translation (m^2, new axes); rotation_covariance: of its rotation.
  Baseline baseline_to(PastFrame& earlier, const Eigen::Isometry3d& T_new_earlier,
                       const Eigen::Matrix3d& translation_covariance, const Eigen::Matrix3d& rotation_covariance) const;
  // Epipolar search from the new edges into earlier frames' edge maps, each
  // edge into the first baseline (shortest first) that measures its depth.
  void temporal_update(std::vector<Baseline>& baselines, std::vector<DetectedEdge>& edges,
                       std::vector<InverseDepth>& state);
  void temporal_requests(const std::vector<Baseline>& baselines, const std::vector<DetectedEdge>& edges,
                         const std::vector<InverseDepth>& state);
  void temporal_fuse(const std::vector<Baseline>& baselines, std::size_t listed, const std::vector<DetectedEdge>& edges,
                     std::vector<InverseDepth>& state);

  DetectorConfig config_;
  RectifiedGeometry geometry_;
  std::unique_ptr<Backend> backend_;
  // The host's per-edge glue (requests, filter updates) over OpenMP's threads,
  // or OpenCV's when the backend has threads of its own on these cores
  // (PoCL): OpenMP's waiting threads would spin against them.
  LoopThreads glue_threads_;
  // The maps' mask and index stay on the backend's device: the detector
  // reads only their lists, and the backend searches and transforms its own copies.
  bool pixels_on_device_;
  EdgeThreshold threshold_;
  std::vector<int> noise_histogram_;
  double gradient_noise_per_grey_;  // gradient noise sigma per grey level of image noise (the blur's alone)
  ModeParams mode_;
  std::optional<SonarAlarm> sonar_;
  // The previous frame's edges and their depth state.
  bool have_previous_ = false;
  Timestamp previous_t_ = 0;
  std::vector<DetectedEdge> previous_;
  cv::Mat1b previous_left_;  // the last used frame's left image: a frozen camera repeats it
  int min_edges_ = 0;        // vision.min_edges scaled with the image area
  Eigen::Isometry3d last_motion_ = Eigen::Isometry3d::Identity();
  GyroBias gyro_bias_;
  double last_dt_ = 0;
  // The last frames' edges (newest last) for the temporal search, each with
  // its pose in a frame fixed at the start (p_frame = T_frame_start p_start).
  // A past frame keeps its edge list only (raster order) and the tag of the
  // backend's device copy; the maps are rebuilt from the list into
  // `earlier_edges_` when the frame is searched. Whole maps kept (4.6 MB a
  // frame at 1280x720, ten frames in mono) had every frame's edges written
  // into buffers long out of cache (docs/PERFORMANCE.md).
  struct PastFrame {
    std::int64_t number = 0;
    std::vector<EdgePixel> edges;
    int strong = 0;
    std::uint64_t device_tag = 0;
    Eigen::Isometry3d T_frame_start = Eigen::Isometry3d::Identity();
    // m^2: of the translation of the step into this frame (its own axes), as tracking knew it;
    // rad^2: of its rotation.
    Eigen::Matrix3d step_covariance = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d step_rotation_covariance = Eigen::Matrix3d::Zero();
  };
  std::deque<PastFrame> past_;
  std::int64_t frame_number_ = 0;
  // The map of the past frame numbered `earlier_number_` (-1: none yet).
  const EdgeMap& earlier_map(PastFrame& past);
  EdgeMap earlier_edges_;
  std::int64_t earlier_number_ = -1;
  // px: the largest disparity the stereo search looks at (B f / the nearest depth).
  double max_disparity() const;
  // Buffers reused from frame to frame.
  EdgeMap left_edges_, right_edges_;
  DistanceField field_;
  std::vector<SearchRequest> requests_;
  std::vector<SearchResult> results_;
  // The stereo search in two parts, the steep edges' with the row band and
  // the shallow ones' without, and where each edge's candidates are listed.
  struct StereoPart {
    std::vector<int> edges;
    std::vector<SearchRequest> requests;
    std::vector<SearchResult> results;
    std::vector<float> listed;
  };
  std::array<StereoPart, 2> stereo_parts_;
  std::vector<const float*> candidates_of_;
  enum class StereoOutcome : std::uint8_t { no_candidate, over_listed, unlike, ambiguous, measured };
  struct StereoEdgeOutcome {
    StereoOutcome outcome;
    bool is_new;  // no depth before the search
  };
  std::vector<StereoEdgeOutcome> stereo_outcome_;  // each edge's, this frame
  std::vector<InverseDepth> state_;            // the new edges' depth state while it is built
  std::vector<TrackedEdge> tracked_, unconfirmed_;
  struct Segment {                             // a temporal search's epipolar segment
    Eigen::Vector3d a, b;
    double rho_lo, rho_hi;
    Eigen::Vector2d p0, dir;
    int baseline = -1;                         // into which baseline (-1: none searched)
  };
  std::vector<Segment> segments_;
  std::vector<Baseline> baselines_;
  std::vector<int> baseline_edges_;
  std::vector<SearchRequest> baseline_requests_;
  std::vector<SearchResult> baseline_results_;
  std::vector<std::vector<float>> baseline_listed_;  // a baseline's listed candidates, its edges in its search's order
  std::vector<const float*> temporal_listed_;        // each edge's, in its baseline's list
  struct Moved {                               // an old edge propagated: the new edge it lands on (-1: none)
    int onto = -1;
    int pixel = -1;                            // the pixel it lands in (y W + x; -1: off the image)
    InverseDepth estimate;
  };
  std::vector<Moved> moved_;
  std::vector<int> holder_;
  std::vector<std::size_t> labelled_;          // which edge a label input belongs to
  std::vector<LabelEdge> label_in_;
  std::vector<bool> obstacle_;
  LabelWorkspace label_workspace_;
};

}  // namespace thinobs
