// thinobs_ros: the detector as a ROS 1 node (docs/ROS.md). Callbacks only
// hand messages over: a stereo pair goes into a one-frame slot (a newer pair
// replaces one still waiting, which is counted as dropped), IMU, odometry and
// sonar messages into an inbox. One worker thread takes the newest pair,
// waits (briefly) until the IMU and odometry cover its time, feeds the
// StreamingDetector as `thinobs run` does, and publishes.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <image_transport/camera_common.h>
#include <image_transport/image_transport.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <deque>
#include <mutex>
#include <sstream>
#include <thread>

#include "host/io/calibration.hpp"
#include "host/io/rectify.hpp"
#include "host/io/sensor_yaml.hpp"
#include "host/pipeline/backends.hpp"
#include "host/pipeline/config.hpp"
#include "host/pipeline/streaming_detector.hpp"
#include "tools/io/results.hpp"
#include "tools/ros/messages.hpp"

namespace thinobs::ros1 {
namespace {
namespace fs = std::filesystem;
using sensor_msgs::Image;
using sensor_msgs::ImageConstPtr;

// What the node is told by its private parameters (docs/ROS.md).
struct NodeParams {
  DetectorConfig config;
  std::string calibration;  // a Kalibr or OpenCV file, or a EuRoC mav0/ folder; empty: the cameras' camera_info
  std::string body_frame = "body";
  std::vector<std::string> sonar_frames, sonar_topics{"sonar0"};
  double max_sample_wait_s = 0.1;  // how long a frame waits for IMU and odometry past its time
  bool approximate_sync = false;   // pair images whose stamps differ (cameras without a common trigger)
  int queue_size = 10;
};

std::vector<std::string> string_list(const ros::NodeHandle& nh, const std::string& name, std::vector<std::string> fallback) {
  std::vector<std::string> list;
  if (nh.getParam(name, list)) return list;
  std::string text;
  if (!nh.getParam(name, text)) return fallback;
  std::istringstream in(text);  // "a b c" or "a,b,c"
  for (std::string item; std::getline(in >> std::ws, item, text.find(',') != std::string::npos ? ',' : ' ');)
    if (!item.empty()) list.push_back(item.substr(0, item.find_last_not_of(' ') + 1));
  return list;
}

// Reads and checks every parameter; throws InputError (the node then exits before any work).
NodeParams read_params(const ros::NodeHandle& pnh) {
  NodeParams p;
  std::string config_file, backend, device, mode;
  if (pnh.getParam("config", config_file) && !config_file.empty()) load_config(config_file, p.config);
  if (pnh.getParam("backend", backend) && !backend.empty()) {
    if (std::find(std::begin(kBackendNames), std::end(kBackendNames), backend) == std::end(kBackendNames))
      throw InputError("parameter ~backend: '" + backend + "' (simd, ref or opencl)");
    p.config.backend = backend;
  }
  if (pnh.getParam("device", device) && !device.empty()) p.config.opencl_device = device;
  if (pnh.getParam("mode", mode) && !mode.empty()) {
    if (mode != "stereo" && mode != "mono") throw InputError("parameter ~mode: '" + mode + "' (stereo or mono)");
    p.config.mode = mode == "mono" ? Mode::mono : Mode::stereo;
  }
  pnh.getParam("calibration", p.calibration);
  pnh.param("body_frame", p.body_frame, p.body_frame);
  p.sonar_frames = string_list(pnh, "sonar_frames", {});
  p.sonar_topics = string_list(pnh, "sonar_topics", p.sonar_topics);
  pnh.param("max_sample_wait_s", p.max_sample_wait_s, p.max_sample_wait_s);
  pnh.param("approximate_sync", p.approximate_sync, p.approximate_sync);
  pnh.param("queue_size", p.queue_size, p.queue_size);
  if (!(p.max_sample_wait_s >= 0)) throw InputError("parameter ~max_sample_wait_s: must be >= 0");
  if (p.queue_size < 1) throw InputError("parameter ~queue_size: must be >= 1");
  return p;
}

// The cameras placed on the body, and the IMU.
struct Rig {
  std::unique_ptr<Rectifier> rectifier;
  Eigen::Isometry3d T_B_imu = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_B_left = Eigen::Isometry3d::Identity();  // the raw left camera
  int width = 0, height = 0;                                   // of the raw images
};

// `where` names the calibration in errors.
Rig make_rig(const NodeParams& p, const StereoCalibration& c, const std::string& where, const Eigen::Isometry3d& T_B_imu) {
  Rig rig;
  rig.T_B_imu = T_B_imu;
  if (p.config.mode == Mode::stereo && !c.right) throw InputError(where + ": has one camera: stereo mode needs two");
  rig.T_B_left = c.left.T_BS;
  rig.width = c.left.width, rig.height = c.left.height;
  try {
    rig.rectifier = std::make_unique<Rectifier>(c.left, p.config.mode == Mode::stereo ? c.right : std::nullopt);
  } catch (const std::invalid_argument& e) {
    throw InputError(where + ": " + e.what());
  }
  if (const auto problem = rig_problem(p.config, rig.rectifier->geometry())) throw InputError(where + ": " + *problem);
  return rig;
}

// ~calibration's cameras: a EuRoC folder's own mountings (and its IMU's),
// else the IMU (Kalibr) or the left camera (OpenCV) is the body.
Rig read_rig(const NodeParams& p) {
  const fs::path file = p.calibration;
  Eigen::Isometry3d T_B_imu = Eigen::Isometry3d::Identity();
  if (fs::is_directory(file) && fs::exists(file / "imu0" / "sensor.yaml")) T_B_imu = yaml::read_imu(file / "imu0" / "sensor.yaml").T_BS;
  return make_rig(p, in_body_frame(read_calibration(file), T_B_imu, Eigen::Isometry3d::Identity()), file.string(), T_B_imu);
}

struct Pair {
  Timestamp t = 0;
  ImageConstPtr left, right;
  std::chrono::steady_clock::time_point received;
};

// What the callbacks hand the worker besides images.
struct Inbox {
  std::vector<ImuSample> imu;
  std::vector<PoseSample> odometry;
  std::vector<SonarReading> sonar;
};

class ThinobsNode {
 public:
  // rig: from ~calibration, or nullopt to build it from camera_info at the first frame.
  ThinobsNode(ros::NodeHandle nh, ros::NodeHandle pnh, NodeParams params, std::optional<Rig> rig)
      : nh_(nh), pnh_(pnh), p_(std::move(params)), rig_(std::move(rig)), overlay_images_(pnh), tf_listener_(tf_) {
    alarm_pub_ = pnh_.advertise<std_msgs::Bool>("alarm", 10);
    obstacles_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("obstacles", 10);
    edges_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("edges", 10);
    overlay_pub_ = overlay_images_.advertise("overlay", 2);
    diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);

    worker_ = std::thread([this] { work(); });
    imu_sub_ = nh_.subscribe("imu0", 1000, &ThinobsNode::on_imu, this);
    odometry_sub_ = nh_.subscribe("odom0", 1000, &ThinobsNode::on_odometry, this);
    if (!p_.sonar_frames.empty())
      for (const std::string& topic : p_.sonar_topics) sonar_subs_.push_back(nh_.subscribe(topic, 100, &ThinobsNode::on_range, this));
    if (p_.config.mode == Mode::mono) {
      const boost::function<void(const ImageConstPtr&)> on_image = [this](const ImageConstPtr& m) { on_pair(m, nullptr); };
      mono_sub_ = nh_.subscribe<Image>("cam0/image_raw", p_.queue_size, on_image);
    } else {
      left_sub_.subscribe(nh_, "cam0/image_raw", p_.queue_size);
      right_sub_.subscribe(nh_, "cam1/image_raw", p_.queue_size);
      if (p_.approximate_sync) {
        approximate_ = std::make_unique<message_filters::Synchronizer<Approximate>>(Approximate(p_.queue_size), left_sub_, right_sub_);
        approximate_->registerCallback(&ThinobsNode::on_pair, this);
      } else {
        exact_ = std::make_unique<message_filters::Synchronizer<Exact>>(Exact(p_.queue_size), left_sub_, right_sub_);
        exact_->registerCallback(&ThinobsNode::on_pair, this);
      }
    }
    std::string inputs = p_.config.mode == Mode::mono ? mono_sub_.getTopic() : left_sub_.getTopic() + " and " + right_sub_.getTopic();
    if (!rig_) {
      const std::string left = p_.config.mode == Mode::mono ? mono_sub_.getTopic() : left_sub_.getTopic();
      info_subs_.push_back(nh_.subscribe<sensor_msgs::CameraInfo>(image_transport::getCameraInfoTopic(left), 2,
                                                                  [this](const sensor_msgs::CameraInfoConstPtr& m) { on_info(m, 0); }));
      if (p_.config.mode == Mode::stereo)
        info_subs_.push_back(nh_.subscribe<sensor_msgs::CameraInfo>(image_transport::getCameraInfoTopic(right_sub_.getTopic()), 2,
                                                                    [this](const sensor_msgs::CameraInfoConstPtr& m) { on_info(m, 1); }));
      for (const ros::Subscriber& s : info_subs_) inputs += " with " + s.getTopic();
    }
    ROS_INFO("thinobs: %s on %s, waiting for %s", p_.config.mode == Mode::mono ? "mono" : "stereo", p_.config.backend.c_str(),
             inputs.c_str());
    diagnostics_timer_ = nh_.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { publish_diagnostics(); });
  }

  ~ThinobsNode() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    if (worker_.joinable()) worker_.join();
    std::vector<double> ms(latencies_.begin(), latencies_.end());
    std::sort(ms.begin(), ms.end());
    const auto at = [&](double q) { return ms.empty() ? 0.0 : ms[static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1))]; };
    ROS_INFO("thinobs: %d frames processed, %d dropped (the detector busy), %d skipped; latency median %.1f ms, p95 %.1f ms, "
             "max %.1f ms (the last %zu frames)",
             processed_.load(), dropped_.load(), skipped_.load(), at(0.5), at(0.95), ms.empty() ? 0.0 : ms.back(), ms.size());
  }

 private:
  using Exact = message_filters::sync_policies::ExactTime<Image, Image>;
  using Approximate = message_filters::sync_policies::ApproximateTime<Image, Image>;

  void on_pair(const ImageConstPtr& left, const ImageConstPtr& right) {
    Pair pair{nanoseconds(left->header.stamp), left, right, std::chrono::steady_clock::now()};
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pending_) {
        ++dropped_;
        ROS_WARN_THROTTLE(1.0, "thinobs: frame %lld dropped: the detector was still busy (%d dropped so far)",
                          static_cast<long long>(pending_->t), dropped_.load());
      }
      pending_ = std::move(pair);
    }
    wake_.notify_all();
  }
  void on_imu(const sensor_msgs::ImuConstPtr& m) {
    hand_over([&](Inbox& in) {
      put_in(in.imu, imu_sample(*m), last_in_.imu);
      if (imu_frame_.empty()) imu_frame_ = m->header.frame_id;
    });
  }
  void on_info(const sensor_msgs::CameraInfoConstPtr& m, int camera) {
    std::lock_guard<std::mutex> lock(mutex_);
    infos_[camera] = m;
  }
  void on_odometry(const nav_msgs::OdometryConstPtr& m) {
    const std::optional<PoseSample> pose = pose_sample(*m);
    if (!pose) {
      ROS_WARN_THROTTLE(1.0, "thinobs: odometry at %lld: orientation not of unit length; skipped",
                        static_cast<long long>(nanoseconds(m->header.stamp)));
      return;
    }
    hand_over([&](Inbox& in) { put_in(in.odometry, *pose, last_in_.odometry); });
  }
  // A ring reading is the Ranges that share a stamp, one per sonar frame; a
  // sonar missing from it counts as no echo.
  void on_range(const sensor_msgs::RangeConstPtr& m) {
    const auto it = std::find(p_.sonar_frames.begin(), p_.sonar_frames.end(), m->header.frame_id);
    if (it == p_.sonar_frames.end()) {
      ROS_WARN_ONCE("thinobs: a Range in frame '%s', which ~sonar_frames does not list: ignored", m->header.frame_id.c_str());
      return;
    }
    std::lock_guard<std::mutex> lock(range_mutex_);
    const Timestamp t = nanoseconds(m->header.stamp);
    if (ranges_.t != t) flush_ranges();
    ranges_.t = t;
    if (ranges_.range_m.empty()) ranges_.range_m.assign(p_.sonar_frames.size(), kNaN), ranges_got_.assign(p_.sonar_frames.size(), false);
    const auto i = static_cast<std::size_t>(it - p_.sonar_frames.begin());
    // REP 117: +inf no echo, -inf closer than min_range.
    ranges_.range_m[i] = std::isfinite(m->range) ? m->range : m->range < 0 ? m->min_range : kNaN;
    ranges_got_[i] = true;
    sonar_max_range_ = m->max_range;
    if (std::all_of(ranges_got_.begin(), ranges_got_.end(), [](bool b) { return b; })) flush_ranges();
  }
  void flush_ranges() {
    if (!ranges_.range_m.empty()) hand_over([&](Inbox& in) { put_in(in.sonar, ranges_, last_in_.sonar); });
    ranges_.range_m.clear();
  }
  // A stream whose time goes back by more than the late window (a bag played
  // again) starts afresh: what still waits of it is the last play's, and
  // would make the new play's samples look late.
  template <class Sample>
  void put_in(std::vector<Sample>& waiting, const Sample& s, std::optional<Timestamp>& last) {
    const auto window = static_cast<Timestamp>(p_.config.stream.late_window_s * 1e9);
    if (last && s.t + window < *last) {
      waiting.erase(std::remove_if(waiting.begin(), waiting.end(), [&](const Sample& w) { return w.t > s.t; }), waiting.end());
      last = s.t;
    } else {
      last = std::max(last.value_or(s.t), s.t);
    }
    waiting.push_back(s);
  }
  template <class F>
  void hand_over(F put) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      put(inbox_);
    }
    wake_.notify_all();
  }

  // Without ~calibration: the cameras of camera_info, the mountings of the
  // left camera and the IMU on body_frame from tf (the body is the left
  // camera where tf has none).
  Rig rig_from_camera_info() {
    sensor_msgs::CameraInfoConstPtr left, right;
    std::string imu_frame;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      left = infos_[0], right = infos_[1];
      imu_frame = imu_frame_;
    }
    const std::string left_topic = info_subs_.at(0).getTopic();
    if (!left || (p_.config.mode == Mode::stereo && !right))
      throw InputError("no camera_info yet on " + (left ? info_subs_.at(1).getTopic() : left_topic) + " (and no ~calibration)");
    const auto mounting = [&](const std::string& frame) -> std::optional<Eigen::Isometry3d> {
      if (frame.empty() || !tf_.canTransform(p_.body_frame, frame, ros::Time(0), ros::Duration(0.5))) return std::nullopt;
      return isometry(tf_.lookupTransform(p_.body_frame, frame, ros::Time(0)).transform);
    };
    StereoCalibration c;
    c.left = camera_from_info(*left, left_topic);
    const std::optional<Eigen::Isometry3d> T_B_left = mounting(left->header.frame_id);
    if (!T_B_left) ROS_WARN("thinobs: no tf %s <- %s: the body is the left camera", p_.body_frame.c_str(), left->header.frame_id.c_str());
    c.left.T_BS = T_B_left.value_or(Eigen::Isometry3d::Identity());
    if (p_.config.mode == Mode::stereo) {
      c.right = camera_from_info(*right, info_subs_.at(1).getTopic());
      c.right->T_BS = c.left.T_BS * left_from_right(*left, *right);
    }
    const std::optional<Eigen::Isometry3d> T_B_imu = mounting(imu_frame);
    if (!imu_frame.empty() && !T_B_imu) ROS_WARN("thinobs: no tf %s <- %s: the IMU is taken at the body's axes", p_.body_frame.c_str(), imu_frame.c_str());
    return make_rig(p_, c, left_topic, T_B_imu.value_or(Eigen::Isometry3d::Identity()));
  }

  // The detector is made at the first frame: the sonar ring (and without
  // ~calibration, the cameras) come from tf and camera_info, which may only then be there.
  bool make_detector() {
    if (!rig_) rig_ = rig_from_camera_info();
    const RectifiedGeometry& g = rig_->rectifier->geometry();
    legend_.disparity_per_inverse_depth = g.disparity_scale();
    legend_.max_disparity = g.disparity_scale() / p_.config.volume.z_min;
    std::optional<SonarRing> ring;
    if (!p_.sonar_frames.empty()) {
      std::vector<Eigen::Isometry3d> poses;
      for (const std::string& frame : p_.sonar_frames) {
        std::string why;
        if (!tf_.canTransform(p_.body_frame, frame, ros::Time(0), ros::Duration(2.0), &why)) {
          ROS_ERROR("thinobs: no transform %s <- %s for the sonar ring: %s", p_.body_frame.c_str(), frame.c_str(), why.c_str());
          return false;
        }
        poses.push_back(isometry(tf_.lookupTransform(p_.body_frame, frame, ros::Time(0)).transform));
      }
      std::string problem;
      const double max_range = sonar_max_range_.load();
      ring = ring_from_poses(poses, max_range > 0 ? max_range : SonarRing{}.max_range, problem);
      if (!ring) {
        ROS_ERROR("thinobs: the sonars of ~sonar_frames: %s", problem.c_str());
        return false;
      }
    }
    const Reporter report = [](Severity s, const std::string& m) {
      if (s == Severity::warning) ROS_WARN("thinobs: %s", m.c_str());
      else ROS_INFO("thinobs: %s", m.c_str());
    };
    detector_.emplace(p_.config, g, ring, rig_->T_B_imu, report);
    // The rectified left camera, where the clouds are, as a frame of tf.
    static_tf_.sendTransform(transform_message(rig_->T_B_left.inverse() * g.T_B_C, left_frame_, camera_frame_, 0));
    return true;
  }

  void drain() {
    Inbox in;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::swap(in, inbox_);
    }
    for (const ImuSample& s : in.imu) {
      detector_->add_imu(s);
      newest_imu_ = std::max(newest_imu_.value_or(s.t), s.t);
    }
    for (const PoseSample& s : in.odometry) detector_->add_odometry(s);
    for (const SonarReading& r : in.sonar) detector_->add_sonar(r);
  }

  void work() {
    FrameResult r;
    for (;;) {
      Pair pair;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return pending_ || stopping_; });
        if (stopping_) return;
        pair = std::move(*pending_);
        pending_.reset();
      }
      try {
        process(pair, r);
      } catch (const std::exception& e) {  // a bad frame is reported and skipped; the node goes on
        ++skipped_;
        ROS_ERROR("thinobs: frame %lld skipped: %s", static_cast<long long>(pair.t), e.what());
      }
    }
  }

  void process(const Pair& pair, FrameResult& r) {
    if (!detector_) {
      left_frame_ = pair.left->header.frame_id.empty() ? "cam0" : pair.left->header.frame_id;
      camera_frame_ = left_frame_ + "_rect";
      if (!make_detector()) throw InputError("no detector yet (see above)");
    }
    if (last_t_ && pair.t <= *last_t_) {
      ROS_WARN("thinobs: frame %lld is not after the last one (%lld): time went back (a bag played again?); the detector starts afresh",
               static_cast<long long>(pair.t), static_cast<long long>(*last_t_));
      detector_.reset();
      last_t_.reset(), newest_imu_.reset();
      r = FrameResult();
      if (!make_detector()) throw InputError("no detector (see above)");
    }
    // Wait until IMU and odometry cover the frame's time and the IMU, the
    // fastest stream, has passed it (so that what was stamped at it on other
    // topics, a sonar reading, is in too); or a newer pair arrives, or the wait runs out.
    const auto wait_start = std::chrono::steady_clock::now();
    const auto deadline = wait_start + std::chrono::duration<double>(p_.max_sample_wait_s);
    drain();
    while (!detector_->ready(pair.t) || (newest_imu_ && *newest_imu_ <= pair.t)) {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!wake_.wait_until(lock, deadline, [&] { return stopping_ || pending_ || !inbox_.imu.empty() || !inbox_.odometry.empty(); }) ||
          stopping_ || pending_)
        break;
      lock.unlock();
      drain();
    }
    drain();
    const double waited_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wait_start).count();
    const RectifiedGeometry& g = rig_->rectifier->geometry();
    const cv::Mat1b left = grey_image(*pair.left, "left image at " + std::to_string(pair.t));
    if (left.cols != rig_->width || left.rows != rig_->height)
      throw InputError("left image " + std::to_string(left.cols) + "x" + std::to_string(left.rows) + " where the calibration is for " +
                       std::to_string(rig_->width) + "x" + std::to_string(rig_->height));
    const cv::Mat1b rect_left = rig_->rectifier->left(left);
    cv::Mat1b rect_right;
    if (pair.right) {
      const cv::Mat1b right = grey_image(*pair.right, "right image at " + std::to_string(pair.t));
      if (right.size() != left.size()) throw InputError("right image of another size than the left");
      rect_right = rig_->rectifier->right(right);
    }
    detector_->process(pair.t, rect_left, rect_right, r);
    last_t_ = pair.t;
    publish(r, rect_left, g);
    ++processed_;
    std::lock_guard<std::mutex> lock(stats_mutex_);
    last_ = r.ms;
    last_edges_ = static_cast<int>(r.edges.size()), last_obstacles_ = r.obstacle_edges;
    last_state_ = r.tracking_lost ? "lost" : r.tracking_unreliable ? "disagrees with odometry" : "tracking";
    last_blind_ = r.blind;
    latency_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - pair.received).count();
    waited_ms_ = waited_ms;
    latencies_.push_back(latency_ms_);
    if (latencies_.size() > 1000) latencies_.pop_front();
  }

  void publish(const FrameResult& r, const cv::Mat1b& rect_left, const RectifiedGeometry& g) {
    std_msgs::Bool alarm;
    alarm.data = r.alarm;
    alarm_pub_.publish(alarm);
    std::vector<CloudPoint> obstacles;
    for (const DetectedEdge& e : r.edges)
      if (e.obstacle) obstacles.push_back(edge_point(e, g));
    obstacles_pub_.publish(cloud_message(obstacles, r.t, camera_frame_, false));
    const float max_sigma = static_cast<float>(p_.config.output_sigma_px);
    if (edges_pub_.getNumSubscribers() > 0)
      edges_pub_.publish(cloud_message(camera_cloud(r, g, max_sigma, p_.config.volume.z_max), r.t, camera_frame_, true));
    if (overlay_pub_.getNumSubscribers() > 0) {
      cv::Mat disparity, sigma;
      dense_maps(r, g, max_sigma, disparity, sigma);
      overlay_pub_.publish(image_message(draw_overlay(rect_left, disparity, obstacle_mask(r, g), result_row(r), legend_), r.t, camera_frame_));
    }
  }

  void publish_diagnostics() {
    diagnostic_msgs::DiagnosticStatus s;
    s.name = "thinobs: detector";
    s.hardware_id = "thinobs";
    const auto add = [&](const std::string& key, const std::string& value) {
      diagnostic_msgs::KeyValue kv;
      kv.key = key, kv.value = value;
      s.values.push_back(kv);
    };
    const int dropped = dropped_.load();
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      s.level = processed_.load() == 0 || dropped > dropped_reported_ || last_state_ == "lost" ? diagnostic_msgs::DiagnosticStatus::WARN
                                                                                               : diagnostic_msgs::DiagnosticStatus::OK;
      s.message = processed_.load() == 0 ? "waiting for frames" : dropped > dropped_reported_ ? "frames dropped" : last_state_;
      add("frames processed", std::to_string(processed_.load()));
      add("frames dropped", std::to_string(dropped));
      add("frames skipped", std::to_string(skipped_.load()));
      add("edges", std::to_string(last_edges_));
      add("obstacle edges", std::to_string(last_obstacles_));
      add("tracking", last_state_);
      add("blind", last_blind_ == Blindness::none ? "no" : blindness_name(last_blind_));
      // From the pair's arrival to its results, of which waiting for IMU and odometry past its time.
      add("latency [ms]", std::to_string(latency_ms_));
      add("waited for samples [ms]", std::to_string(waited_ms_));
      const std::pair<const char*, double> stages[] = {{"edges", last_.edges},       {"distance", last_.distance},
                                                       {"tracking", last_.tracking}, {"mapping", last_.mapping},
                                                       {"temporal", last_.temporal}, {"stereo", last_.stereo},
                                                       {"labelling", last_.labelling}, {"total", last_.total}};
      for (const auto& [stage, ms] : stages) add(std::string("ms ") + stage, std::to_string(ms));
    }
    dropped_reported_ = dropped;
    diagnostic_msgs::DiagnosticArray a;
    a.header.stamp = ros::Time::now();
    a.status.push_back(s);
    diagnostics_pub_.publish(a);
  }

  ros::NodeHandle nh_, pnh_;
  NodeParams p_;
  std::optional<Rig> rig_;  // the worker's once made
  OverlayLegend legend_;
  image_transport::ImageTransport overlay_images_;
  ros::Subscriber mono_sub_;
  message_filters::Subscriber<Image> left_sub_, right_sub_;  // raw images (compressed ones: image_transport's republish)
  std::unique_ptr<message_filters::Synchronizer<Exact>> exact_;
  std::unique_ptr<message_filters::Synchronizer<Approximate>> approximate_;
  ros::Subscriber imu_sub_, odometry_sub_;
  std::vector<ros::Subscriber> sonar_subs_;
  ros::Publisher alarm_pub_, obstacles_pub_, edges_pub_, diagnostics_pub_;
  image_transport::Publisher overlay_pub_;
  ros::WallTimer diagnostics_timer_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  std::vector<ros::Subscriber> info_subs_;
  tf2_ros::StaticTransformBroadcaster static_tf_;

  std::mutex mutex_;  // pending_, inbox_, last_in_, stopping_, infos_, imu_frame_
  std::condition_variable wake_;
  std::optional<Pair> pending_;
  Inbox inbox_;
  struct {
    std::optional<Timestamp> imu, odometry, sonar;
  } last_in_;  // each stream's last time handed over
  bool stopping_ = false;
  sensor_msgs::CameraInfoConstPtr infos_[2];
  std::string imu_frame_;
  std::mutex range_mutex_;
  SonarReading ranges_;  // the ring reading being gathered
  std::vector<bool> ranges_got_;
  std::atomic<double> sonar_max_range_{0};  // the Ranges' own
  std::thread worker_;

  // The worker's own.
  std::optional<StreamingDetector> detector_;
  std::optional<Timestamp> last_t_, newest_imu_;
  std::string left_frame_, camera_frame_;

  std::atomic<int> processed_{0}, dropped_{0}, skipped_{0};
  int dropped_reported_ = 0;
  std::mutex stats_mutex_;  // the last frame's numbers, for diagnostics
  StageTimes last_;
  int last_edges_ = 0, last_obstacles_ = 0;
  std::string last_state_ = "no frame yet";
  Blindness last_blind_ = Blindness::none;
  double latency_ms_ = 0, waited_ms_ = 0;
  std::deque<double> latencies_;  // the last frames' latency, the wait for samples in it
};

}  // namespace
}  // namespace thinobs::ros1

namespace {
volatile std::sig_atomic_t stop_requested = 0;
extern "C" void request_stop(int) { stop_requested = 1; }
}  // namespace

int main(int argc, char** argv) {
  // Our own Ctrl-C: the node stops its worker and says what it did before ROS shuts down.
  ros::init(argc, argv, "thinobs", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  ros::NodeHandle nh, pnh("~");
  std::optional<thinobs::ros1::ThinobsNode> node;
  try {
    thinobs::ros1::NodeParams params = thinobs::ros1::read_params(pnh);
    std::optional<thinobs::ros1::Rig> rig;
    if (!params.calibration.empty()) rig = thinobs::ros1::read_rig(params);  // before any work
    // The backend once now: OpenCL's programs are built (and kept for the
    // process) before the first frame, which would otherwise wait seconds for them.
    thinobs::make_backend(params.config.backend, params.config.opencl_device,
                          [](thinobs::Severity, const std::string& m) { ROS_WARN("thinobs: %s", m.c_str()); });
    node.emplace(nh, pnh, std::move(params), std::move(rig));
  } catch (const std::exception& e) {
    ROS_FATAL("thinobs: %s", e.what());
    return 2;
  }
  ros::AsyncSpinner spinner(1);
  spinner.start();
  while (!stop_requested && ros::ok()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  spinner.stop();
  node.reset();
  ros::shutdown();
  return 0;
}
