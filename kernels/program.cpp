#include "kernels/program.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "stages/stages.hpp"

namespace thinobs::opencl {

namespace {

constexpr std::pair<int, int> kTiles[] = {{16, 16}, {16, 8}, {16, 4}, {8, 4}, {4, 4}, {2, 2}, {1, 1}};
// A GPU's work-groups: its own maximum or this (or $THINOBS_OPENCL_WORK_GROUP),
// whichever is less. Embedded GPUs often report 256 or more but run a kernel
// of many registers only in smaller groups, or slowly.
constexpr std::size_t kMaxGpuWorkGroup = 128;

// An environment variable's whole number (at least `least`), or `unset`.
long whole_number_from(const char* variable, long least, long unset, const char* of_what) {
  const char* env = std::getenv(variable);
  if (!env || !*env) return unset;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (*end || v < least)
    throw std::runtime_error(std::string(variable) + "=" + env + ": not a whole number of " + of_what + ", at least " +
                             std::to_string(least));
  return v;
}

std::size_t gpu_work_group(const DeviceInfo& d) {
  return std::min(d.max_work_group, static_cast<std::size_t>(whole_number_from(
                                        kWorkGroupVariable, 1, static_cast<long>(kMaxGpuWorkGroup), "work-items")));
}

// Does a hysteresis tile (a work-group a tile) fit what the device reports
// and a GPU's work-groups of at most `group`?
bool tile_fits(const DeviceInfo& d, std::size_t group, int w, int h) {
  const std::size_t bytes = static_cast<std::size_t>(w + 2) * (h + 2) + 64;
  return static_cast<std::size_t>(w) * h <= group &&
         static_cast<std::size_t>(w) <= d.max_item_sizes[0] &&
         static_cast<std::size_t>(h) <= d.max_item_sizes[1] && bytes <= d.local_memory;
}

void choose_launch_shapes(Program& p, bool cpu, bool narrow, std::size_t gpu_group) {
  const DeviceInfo& d = p.device;
  // A CPU: twice the device's own int vector width (two registers a vector),
  // at most OpenCL C's 16: a work-item's fixed costs (a row's borders, a
  // strip's ring, PoCL's loop over work-items) then spread over more pixels.
  p.pixels_per_item = 1;
  while (cpu && p.pixels_per_item < 16 && p.pixels_per_item <= d.native_int_width) p.pixels_per_item *= 2;
  if (narrow) p.pixels_per_item = std::max(2, p.pixels_per_item / 2);
  // A GPU: 32 pixels of a row (coalesced) by as many rows as the group takes,
  // 4 in 128. A CPU: 8 vectors by 8 rows, so that a row's few vectors are not
  // rounded up to many idle work-items.
  const std::size_t group = cpu ? d.max_work_group : gpu_group;
  p.local_x = std::min<std::size_t>(cpu ? 8 : 32, std::min(group, d.max_item_sizes[0]));
  p.local_y = std::max<std::size_t>(1, std::min<std::size_t>({cpu ? 8u : group, group / p.local_x, d.max_item_sizes[1]}));
  p.local_walk = cpu ? 1 : std::min<std::size_t>(64, std::min(group, d.max_item_sizes[0]));
}

// The largest tile that both the device and the built kernel take (its
// registers and local memory can lower the device's limit).
std::unique_ptr<Program> build(const DeviceInfo& device, KernelShape shape) {
  const bool cpu = shape == KernelShape::cpu || shape == KernelShape::cpu_narrow;
  auto p = std::make_unique<Program>();
  p->device = device;
  p->serial_hysteresis = cpu;
  p->context = cl::Context(device.device);
  p->rounding_ulps = static_cast<int>(whole_number_from(kRoundingVariable, 0, 0, "ulps"));
  const std::size_t gpu_group = cpu ? 0 : gpu_work_group(device);
  choose_launch_shapes(*p, cpu, shape == KernelShape::cpu_narrow, gpu_group);
  // A CPU: a work-item a tile, its stack of TILE_W * TILE_H ushorts (32 KB)
  // private memory. Large tiles: fewer borders to scan and fewer passes for a
  // chain to cross them (64x32 took 1.3 ms a frame at 640x480).
  if (cpu) {
    p->tile_w = 256, p->tile_h = 64;
    p->options = build_options(*p);
    p->program = build_source(p->context, device, kernel_source(), p->options);
    return p;
  }
  for (const auto& [w, h] : kTiles) {
    if (!tile_fits(device, gpu_group, w, h)) continue;
    p->tile_w = w, p->tile_h = h;
    p->options = build_options(*p);
    p->program = build_source(p->context, device, kernel_source(), p->options);
    const cl::Kernel hysteresis(p->program, "hysteresis_pass");
    if (hysteresis.getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(device.device) >= static_cast<std::size_t>(w) * h)
      return p;
  }
  throw std::runtime_error("no hysteresis tile fits the work-groups of " + device.name);
}

}  // namespace

std::string build_options(const Program& p) {
  std::string o = "-cl-std=CL1.2 -DBLUR_SHIFT=" + std::to_string(2 * EdgePlan::kTapBits - EdgePlan::kBlurBits) +
                  " -DPIXELS_PER_ITEM=" + std::to_string(p.pixels_per_item) +
                  " -DMAX_BLUR_RADIUS=" + std::to_string(Program::kMaxBlurRadius) +
                  " -DHYSTERESIS_SERIAL=" + std::to_string(p.serial_hysteresis ? 1 : 0) +
                  " -DTILE_W=" + std::to_string(p.tile_w) + " -DTILE_H=" + std::to_string(p.tile_h);
  // Division and square root as the host rounds them, for ref/'s bits: the
  // device's own where it rounds them correctly, else the kernels' integer
  // ones (stages/formulas.h). The rounding test makes the device's own
  // round off and flush denormals.
  if (p.rounding_ulps > 0) o += " -DROUNDING_ULPS=" + std::to_string(p.rounding_ulps) + " -cl-denorms-are-zero";
  if (p.device.correctly_rounded && p.rounding_ulps == 0) o += " -cl-fp32-correctly-rounded-divide-sqrt";
  else o += " -DSOFT_DIVIDE_SQRT=1";
  return o;
}

cl::Program build_source(const cl::Context& context, const DeviceInfo& device, const std::string& source,
                         const std::string& options) {
  cl::Program program(context, source);
  try {
    program.build({device.device}, options.c_str());
  } catch (const cl::Error&) {
    std::string log;
    try {
      log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device.device);
    } catch (const cl::Error&) {
      log = "(no build log)";
    }
    throw std::runtime_error("the OpenCL kernels did not build on " + device.name + " with '" + options + "':\n" + log);
  }
  return program;
}

const Program& program_for(const DeviceInfo& device, KernelShape shape) {
  static std::mutex mutex;
  // Kept to the end of the process and never destroyed: at exit the OpenCL
  // runtime may already be torn down (releasing into oclgrind's then corrupts its heap).
  static auto& built = *new std::map<std::pair<cl_device_id, KernelShape>, std::unique_ptr<Program>>;
  if (shape == KernelShape::automatic) shape = device.type == "CPU" ? KernelShape::cpu : KernelShape::gpu;
  const std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<Program>& p = built[{device.device(), shape}];
  if (!p) p = build(device, shape);
  return *p;
}

}  // namespace thinobs::opencl
