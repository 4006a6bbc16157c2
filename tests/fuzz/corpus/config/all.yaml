# thinobs detector configuration: every parameter with its value.
# Pass a file with any subset of it to `thinobs run --config FILE`.
mode: stereo
backend: simd             # simd, ref or opencl
device: ""               # opencl: P:D or part of a name (`thinobs devices`); empty: $THINOBS_OPENCL_DEVICE, else the first GPU

edges:
  sigma0: 1.2           # px, the finer Gaussian of the DoG (in [0.5, 5])
  sigma_ratio: 1.2599        # the coarser Gaussian's sigma over sigma0 (in (1, 3])
  high_threshold: 8             # grey levels/px: strong edge (start value when controlled) (> 0)
  low_threshold: 4             # grey levels/px: weak edge, kept when linked to a strong one (> 0)
  line_boost: 1             # 1: a thin structure's flanks (an opposite crossing close by) count 3 times as strong; 0: off (in [0, 1])
  noise_floor_sigmas: 3             # ... only a crossing this many sigmas of the frame's gradient noise above zero (0: any) (>= 0)

threshold:
  target_edges: 24000         # edges per 640x480 frame the thresholds follow (0: fixed) (>= 0)
  low_over_high: 0.5           # the weak threshold as a share of the strong one (in (0, 1])
  min_high: 1             # lowest strong threshold the controller may set (> 0)
  max_high: 100           # highest strong threshold the controller may set (> 0)
  gain: 0.5           # exponent of the correction (count / target)^gain, at most (in (0, 2])
  min_gain: 0.0625        # the smallest it halves to when the count crosses the target (> 0)

search:
  max_angle_deg: 45            # gradient directions of a match agree within this (in (0, 90])
  max_magnitude_ratio: 2             # gradient magnitudes of a match within this factor (>= 1)

tracker:
  search_radius_px: 10            # a warped edge matches the nearest new edge within this; edges landing within it of the border are not counted (in (0, 64])
  huber_px: 1             # robust weight: quadratic within, linear beyond (> 0)
  max_angle_deg: 45            # gradient directions of a tracking match agree within this (in (0, 90])
  prior_rotation_sigma: 0.002         # rad: noise of odometry's rotation, no gyro (lambda_w = 1/sigma^2) (> 0)
  gyro_rotation_sigma: 0.00025       # rad: noise of a gyro's rotation over a frame, its bias taken out (> 0)
  learn_gyro_bias: 1             # 1: learn the gyro's bias from tracking and take it out; 0: the gyro as it is (in [0, 1])
  gyro_bias_sigma: 0.005         # rad/s: the gyro's bias expected before any frame is tracked (>= 0)
  gyro_bias_walk: 0.0005        # rad/s per sqrt(s): how fast the gyro's bias wanders (>= 0)
  gravity_tilt_sigma: 0.005         # rad: noise of the accelerometer's up a frame, the wheels' acceleration out (0: gravity not used) (>= 0)
  accel_tilt_sigma: 0.02          # rad: the accelerometer's own tilt expected (its bias over g) (>= 0)
  edge_pull_sigma: 0.01          # rad/s: a pull of the edges on pitch and roll that lasts, told from the bias by gravity (>= 0)
  edge_pull_time: 2             # s: how long such a pull lasts (>= 0)
  prior_translation_sigma: 0.002         # m: noise of odometry's translation across its step (lambda_v) (> 0)
  prior_along_track_sigma: 0.01          # m: and along its step (wheel radius, slip: the edges measure it) (> 0)
  depth_noise_correction: 1             # 1: the depths' noise taken out of the tracked translation (no shortening); 0: not (in [0, 1])
  guess_rotation_sigma: 0.02          # rad: noise of a constant-velocity rotation (no odometry, no gyro) (> 0)
  guess_translation_sigma: 0.02          # m: noise of a constant-velocity translation (no odometry) (> 0)
  effective_edges: 100           # the edge term counts as at most this many independent matches (0: all) (>= 0)
  max_iterations: 12            # Levenberg-Marquardt iterations at most (in [1, 1000])
  max_edges: 1500          # track with at most this many edges, every k-th of those certain enough (0: all) (>= 0)
  min_matches: 30            # fewer matched edges: tracking is lost, the map restarts (>= 1)
  min_match_share: 0.2           # or fewer than this share of the tracked edges (in [0, 1])

rig:
  min_baseline_m: 0.01          # m: a stereo rig's baseline must be at least this (a calibration in millimetres stops the run) (> 0)
  max_baseline_m: 2             # m: and at most this (> 0)

tracker:
  prior_disagreement: 0.25          # a tracked step farther from the odometry's than this share of its length (+ 3 prior_translation_sigma) is flagged unreliable (> 0)

vision:
  dark_level: 16            # grey level: a pixel at or below is black (in [0, 255])
  bright_level: 239           # grey level: a pixel at or above is white (in [0, 255])
  clipped_share: 0.98          # a frame with this share of black (white) pixels is flagged dark (saturated) (in (0, 1])
  frozen_mean_diff: 0.5           # grey levels: an image this close to the last, while the odometry moved, is frozen (not used) (>= 0)
  min_edges: 1000          # per 640x480 frame (scaled with the area): fewer edges are flagged few_edges (>= 0)

mapping:
  stereo_min_depth_m: 0             # m: nearest depth the stereo search looks at: a new edge searches disparities up to B f / this (0: the volume's z_min) (>= 0)
  stereo_sigma_px: 0.5           # px: disparity noise of one clean stereo match (> 0)
  stereo_row_band: 1             # a steep edge's (normal within 45 degrees of the row) stereo candidates include the edges of this many rows above and below (in [0, 8])
  stereo_max_listed: 32            # stereo candidates compared by grey levels, at most (more: their spread stands) (in [1, 1024])

stereo_match:
  window_radius: 2             # px: the views are compared over (2r + 1)^2 pixels (ZNCC) (in [1, 15])
  equal_merit_factor: 1.5           # candidates whose 1 - ZNCC is within this factor of the best's ... (>= 1)
  equal_merit_floor: 0.02          # ... plus this are of equal merit: their spread is the variance (>= 0)
  min_correlation: 0             # a best candidate's ZNCC below this is no match (in [-1, 1])
  same_place_px: 1             # px: equal-merit candidates closer than this are one place; several places: no measurement (> 0)
  compare_propagated: 1             # 1: a propagated edge's candidates are compared by grey levels too; 0: only a new edge's (in [0, 1])

mapping:
  temporal_sigma_px: 0.5           # px: position noise of one clean temporal match (> 0)
  propagate_match_px: 1.5           # px: a propagated edge takes the new edge within this (in (0, 64])
  process_sigma: 0.01          # 1/m per frame: inverse-depth noise the motion model leaves out (>= 0)
  min_rho: 0.05          # 1/m: farthest depth a new edge is searched at (1/min_rho m) (> 0)
  max_rho: 4             # 1/m: nearest depth a new edge is searched at (> 0)
  min_parallax_px: 1             # px: a shorter epipolar segment gives no observation (>= 0)
  min_aperture_cos: 0.3           # a temporal match's variance grows as 1/cos^2 (edge normal to search line), cos >= this (in (0, 1])
  stereo_min_aperture_cos: 0.3           # the same for a stereo match (the search line is the row) (in (0, 1])
  temporal_frames: 4             # stereo: the temporal search looks this many frames back (in [1, 64])
  temporal_long_frames: 8             # stereo: and twice, four times as far, up to this many frames, for edges that need it (in [1, 64])
  temporal_max_listed: 0             # stereo: temporal candidates listed, at most; at several places or more than listed: no measurement (0: their mean) (in [0, 1024])
  temporal_min_flow: 4             # px per 1/m: an edge moving less across itself at a baseline takes the next longer one (>= 0)
  track_sigma_px: 2             # px: only edges whose disparity sigma is below this carry the pose (> 0)
  track_min_frames: 2             # stereo: edges matched in this many frames carry the pose first; the rest fill the tracker's budget (>= 0)
  output_sigma_px: 8             # px: edges whose disparity sigma is above this are not written out (> 0)

mono:
  initial_rho: 0.5           # 1/m: a new edge's inverse depth before its first observation (mono) (> 0)
  initial_sigma: 1             # 1/m: and its sigma, fused with that observation (> 0)
  track_sigma: 0.05          # 1/m: only edges whose inverse-depth sigma is below this carry the pose (0: the odometry is the motion) (>= 0)
  effective_edges: 10            # tracker.effective_edges in mono: the odometry carries the translation, the edges correct the rotation (>= 0)
  translation_sigma: 0.002         # m: odometry's translation noise in mono, every direction (its only scale) (> 0)
  temporal_frames: 10            # the temporal search looks this many frames back (stereo: mapping.temporal_frames) (in [1, 64])
  temporal_long_frames: 10            # mapping.temporal_long_frames in mono (in [1, 64])
  temporal_max_listed: 16            # mapping.temporal_max_listed in mono (in [0, 1024])
  depth_sigma_th: 0.05          # m: labels.depth_sigma_th in mono (one camera's depths err more) (> 0)
  t_th: 2             # labels.t_th in mono (its depths build up over frames) (>= 0)
  alarm_edges: 30            # labels.alarm_edges in mono (fewer of its edges are labelled) (>= 1)

labels:
  depth_sigma_th: 0.11          # m: an obstacle edge's depth sigma (sigma_rho / rho^2) is below this (> 0)
  t_th: 1             # an obstacle edge was matched in more frames than this (>= 0)
  cnt_l: 20            # filter small components only from this many obstacle edges (>= 0)
  cnt_h: 4000          # ... up to this many (>= 0)
  n_t: 4             # px: neighbourhood (L1) of the component filter, its cell size (in [1, 64])
  min_component: 12            # obstacle edges a component needs to stay (>= 0)
  alarm_edges: 60            # vision alarm at this many obstacle edges (before growth) at 640x480, scaled with the square root of the image area (>= 1)
  grow_sigma_factor: 3             # growth: an edge in S one frame short of t_th or this many times less certain joins the labels (0: off) ... (>= 0)
  grow_cells: 2             # ... when labels within this many cells (n_t px) either way ... (in [0, 64])
  grow_agree_sigmas: 2             # ... lie at its depth: their mean within this many of its depth sigmas (>= 0)
  min_step_m: 0.002         # m: a frame counts toward t only when the camera moved this far since the last (standing still, views repeat their errors) (>= 0)
  ray_margin_sigmas: 2             # an obstacle edge's ray is inside S's sides over this many depth sigmas either way (0: its point alone) (>= 0)

volume:  # only when set here; else the sequence's gt/volume.yaml
  x_min: -0.3          # m, left camera frame (x right): the obstacle volume S (finite)
  x_max: 0.3           # m (finite)
  y_min: -0.45         # m (y down): top of S (finite)
  y_max: 0.27          # m: bottom of S, a few cm above the floor (finite)
  z_min: 0.25          # m (z forward): nearest (>= 0)
  z_max: 1.5           # m: farthest (> 0)
