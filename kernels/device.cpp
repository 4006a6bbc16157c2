#include "kernels/device.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace thinobs::opencl {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string type_name(cl_device_type t) {
  if (t & CL_DEVICE_TYPE_GPU) return "GPU";
  if (t & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
  if (t & CL_DEVICE_TYPE_CPU) return "CPU";
  return "other";
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

std::vector<DeviceInfo> list_devices() {
  std::vector<DeviceInfo> out;
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error&) {
    return out;  // no ICD, or an ICD without platforms: no OpenCL here
  }
  for (std::size_t p = 0; p < platforms.size(); ++p) {
    std::vector<cl::Device> devices;
    try {
      platforms[p].getDevices(CL_DEVICE_TYPE_ALL, &devices);
    } catch (const cl::Error&) {
      continue;  // a platform with no device says so by an error
    }
    for (std::size_t d = 0; d < devices.size(); ++d) {
      DeviceInfo info;
      info.platform = static_cast<int>(p), info.index = static_cast<int>(d);
      info.platform_name = trimmed(platforms[p].getInfo<CL_PLATFORM_NAME>());
      info.name = trimmed(devices[d].getInfo<CL_DEVICE_NAME>());
      info.type = type_name(devices[d].getInfo<CL_DEVICE_TYPE>());
      info.version = trimmed(devices[d].getInfo<CL_DEVICE_VERSION>());
      info.compute_units = static_cast<int>(devices[d].getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>());
      info.max_work_group = devices[d].getInfo<CL_DEVICE_MAX_WORK_GROUP_SIZE>();
      const std::vector<std::size_t> items = devices[d].getInfo<CL_DEVICE_MAX_WORK_ITEM_SIZES>();
      for (std::size_t k = 0; k < 2 && k < items.size(); ++k) info.max_item_sizes[k] = items[k];
      info.local_memory = devices[d].getInfo<CL_DEVICE_LOCAL_MEM_SIZE>();
      info.native_int_width = static_cast<int>(devices[d].getInfo<CL_DEVICE_NATIVE_VECTOR_WIDTH_INT>());
      info.correctly_rounded = devices[d].getInfo<CL_DEVICE_SINGLE_FP_CONFIG>() & CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT;
      info.device = devices[d];
      out.push_back(info);
    }
  }
  return out;
}

std::string describe(const DeviceInfo& d) {
  std::ostringstream s;
  s << d.platform << ":" << d.index << "  " << d.platform_name << " / " << d.name << "  (" << d.type << ", "
    << d.version << ", " << d.compute_units << " compute units, work-groups up to " << d.max_work_group << ", "
    << d.native_int_width << " int lanes"
    << ", correctly rounded divide and sqrt: " << (d.correctly_rounded ? "yes" : "no") << ")";
  return s.str();
}

DeviceInfo choose_device(const std::string& spec_given) {
  const std::vector<DeviceInfo> devices = list_devices();
  if (devices.empty())
    throw std::runtime_error("no OpenCL device on this machine (is an OpenCL driver such as pocl-opencl-icd installed?)");
  std::string spec = spec_given;
  if (spec.empty()) {
    const char* env = std::getenv(kDeviceVariable);
    spec = env ? env : "";
  }
  if (spec.empty()) {
    for (const DeviceInfo& d : devices)
      if (d.type == "GPU") return d;
    return devices.front();
  }
  int p = -1, k = -1;
  char colon = 0, rest = 0;
  std::istringstream numbers(spec);
  const bool numeric = (numbers >> p) && (!(numbers >> colon) || (colon == ':' && (numbers >> k) && !(numbers >> rest)));
  for (const DeviceInfo& d : devices) {
    if (numeric ? d.platform == p && (k < 0 || d.index == k)
                : lower(d.platform_name + " / " + d.name + " " + d.type).find(lower(spec)) != std::string::npos)
      return d;
  }
  std::string known;
  for (const DeviceInfo& d : devices) known += "\n  " + describe(d);
  throw std::runtime_error("no OpenCL device matches '" + spec + "'; this machine has:" + known);
}

}  // namespace thinobs::opencl

namespace thinobs {

std::vector<std::string> describe_opencl_devices() {
  std::vector<std::string> lines;
  for (const opencl::DeviceInfo& d : opencl::list_devices()) lines.push_back(opencl::describe(d));
  return lines;
}

}  // namespace thinobs
