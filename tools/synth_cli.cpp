#include "tools/synth_cli.hpp"

#include <iostream>
#include <sstream>

#include "tools/progress.hpp"
#include "tools/synth/sequence_writer.hpp"

namespace thinobs::cli {
namespace fs = std::filesystem;

namespace {

std::pair<int, int> parse_size(const std::string& s) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(s);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || w < 16 || h < 16 || w > 8192 || h > 8192)
    throw CLI::ValidationError("--size", "expected WxH, e.g. 640x480, got '" + s + "'");
  return {w, h};
}

// "AT:SECONDS" or, for a turn, "AT:SECONDS:DEGREES".
synth::MotionEvent parse_event(const std::string& option, const std::string& text, synth::MotionEvent::Kind kind) {
  synth::MotionEvent e;
  e.kind = kind;
  std::istringstream in(text);
  char c1 = 0, c2 = 0;
  const bool turn = kind == synth::MotionEvent::Kind::turn;
  const bool ok = (in >> e.start_s >> c1 >> e.duration_s) && c1 == ':' && (!turn || ((in >> c2 >> e.yaw_deg) && c2 == ':'));
  if (!ok || !(in >> std::ws).eof() || !(e.start_s >= 0) || !(e.duration_s > 0))
    throw CLI::ValidationError(option, std::string("expected AT:SECONDS") + (turn ? ":DEGREES" : "") +
                                           " with AT >= 0 and SECONDS > 0, got '" + text + "'");
  return e;
}

}  // namespace

CLI::App* add_synth_command(CLI::App& app, SynthArgs& a) {
  auto* c = app.add_subcommand("synth", "render a sequence with exact ground truth (DATA.md)");
  c->add_option("--scene", a.scene, "scene kind (see --list)");
  c->add_option("--seed", a.seed, "random seed: the same seed gives the same sequence");
  c->add_option("-o,--out", a.out, "output folder");
  c->add_option("--size", a.size, "image size WxH (320x240, 640x480, 1280x720, ...)");
  c->add_option("--frames", a.frames, "number of frames at 20 Hz (default: the scene's)");
  c->add_option("--gt-every", a.gt_every, "per-pixel ground truth (gt/disparity, gt/obstacle) at every Nth frame only")
      ->check(CLI::PositiveNumber);
  c->add_flag("--list", a.list, "print the scene kinds, one a line");
  c->add_option("--set", a.set, "render a whole set into -o: 'standard' or 'validation'");
  c->add_option("--photos", a.photo_dirs,
                "with --set validation: folders to find its photographs in (default: Debian's opencv-doc images "
                "and the repository's real frames)");
  c->add_option("--speed", a.speed, "forward speed [m/s] (default: from the seed, 0.2-0.8)");
  c->add_option("--thickness-mm", a.thickness, "thickness of the thin obstacles [mm] (default: 2-15 from the seed)");
  c->add_option("--contrast", a.contrast, "obstacle against background: dark, light or low");
  c->add_option("--albedo", a.albedo, "the thin obstacles' albedo, 0..1 (instead of --contrast)");
  c->add_option("--height-offset", a.height_offset,
                "thin obstacles' height above (+) or below (-) the camera's [m]: a cable's middle, a catenary's lowest point");
  c->add_option("--texture,--photo", a.photos, "image files to paper the walls, floor and boxes with (repeatable)");
  c->add_flag("--lamps", a.lamps, "ceiling lamps beside the directional light");
  c->add_option("--stop", a.stops, "stand still: AT:SECONDS (repeatable; ramps included)");
  c->add_option("--turn", a.turns, "turn on the spot: AT:SECONDS:DEGREES (counter-clockwise seen from above)");
  c->add_option("--reverse", a.reverses, "drive backwards: AT:SECONDS");
  c->add_flag("--motion-blur", a.blur, "blur by the motion during the exposure");
  c->add_option("--exposure-ms", a.exposure_ms, "exposure time for --motion-blur [ms]");
  c->add_flag("--jitter", a.jitter, "jittered sample positions (another anti-aliasing)");
  c->add_option("--gamma", a.gamma, "camera response: out = 255 (in/255)^(1/gamma) (1: linear)");
  c->add_option("--vignetting", a.vignetting, "light's fall-off at the image corners, 0..1");
  c->add_option("--lens-blur", a.lens_blur, "sigma of the lens's Gaussian blur [px]");
  c->add_option("--read-noise", a.read_noise, "sensor read noise [grey levels]");
  c->add_option("--mean-grey", a.mean_grey, "auto-exposure's target mean grey level");
  c->add_option("--jpeg", a.jpeg, "pass the frames through a JPEG encoder of this quality (1-100)")->check(CLI::Range(0, 100));
  c->add_flag("--no-imu-noise", a.no_imu_noise, "an ideal IMU (no noise, no bias)");
  return c;
}

int synth_command(const SynthArgs& a) {
  if (a.list) {
    for (const auto& k : synth::scene_kinds()) std::cout << k.name << "\n";
    return 0;
  }
  if (a.out.empty()) throw CLI::RequiredError("-o");
  if (!a.set.empty()) {
    std::vector<synth::SetEntry> entries;
    if (a.set == "standard") {
      entries = synth::standard_set();
    } else if (a.set == "validation") {
      std::vector<fs::path> dirs(a.photo_dirs.begin(), a.photo_dirs.end());
      entries = synth::validation_set(dirs.empty() ? synth::default_photo_dirs() : dirs);
    } else {
      throw CLI::ValidationError("--set", "expected 'standard' or 'validation', got '" + a.set + "'");
    }
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const auto& e = entries[i];
      std::cerr << "[" << i + 1 << "/" << entries.size() << "] " << e.name << " (" << e.options.scene << ", "
                << e.options.width << "x" << e.options.height << ")\n";
      synth::write_sequence(e.options, fs::path(a.out) / e.name, progress_line("  frames"));
    }
    return 0;
  }
  synth::SynthOptions o;
  o.scene = a.scene;
  o.seed = a.seed;
  std::tie(o.width, o.height) = parse_size(a.size);
  o.frames = a.frames;
  o.gt_every = a.gt_every;
  synth::SceneVariant& v = o.variant;
  if (a.speed > 0) v.speed = a.speed;
  if (a.thickness > 0) v.thickness_mm = a.thickness;
  if (!a.contrast.empty()) {
    if (a.contrast == "dark") v.contrast = synth::Contrast::dark;
    else if (a.contrast == "light") v.contrast = synth::Contrast::light;
    else if (a.contrast == "low") v.contrast = synth::Contrast::low;
    else throw CLI::ValidationError("--contrast", "expected dark, light or low");
  }
  if (a.albedo >= 0) {
    if (a.albedo > 1) throw CLI::ValidationError("--albedo", "expected 0..1");
    v.obstacle_albedo = a.albedo;
  }
  if (a.height_offset < 1e8) v.height_offset_m = a.height_offset;
  v.photos = a.photos;
  v.lamps = a.lamps;
  using K = synth::MotionEvent::Kind;
  for (const auto& s : a.stops) v.events.push_back(parse_event("--stop", s, K::stop));
  for (const auto& s : a.turns) v.events.push_back(parse_event("--turn", s, K::turn));
  for (const auto& s : a.reverses) v.events.push_back(parse_event("--reverse", s, K::reverse));
  std::sort(v.events.begin(), v.events.end(), [](const auto& x, const auto& y) { return x.start_s < y.start_s; });
  o.render.motion_blur = a.blur;
  o.render.exposure_s = a.exposure_ms / 1000.0;
  o.render.jitter = a.jitter;
  o.imaging.gamma = a.gamma, o.imaging.vignetting = a.vignetting, o.imaging.lens_blur_px = a.lens_blur;
  o.imaging.read_noise = a.read_noise, o.imaging.mean_grey = a.mean_grey, o.imaging.jpeg_quality = a.jpeg;
  o.imu_noise = !a.no_imu_noise;
  const int n = synth::write_sequence(o, a.out, progress_line("synth " + a.scene));
  std::cerr << "wrote " << n << " frames to " << a.out << "\n";
  return 0;
}

}  // namespace thinobs::cli
