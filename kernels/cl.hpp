#pragma once
// The Khronos C++ bindings, as every OpenCL file of thinobs uses them: OpenCL
// 1.2 (what embedded GPUs and PoCL offer), errors as cl::Error exceptions.
#define CL_HPP_TARGET_OPENCL_VERSION 120
#define CL_HPP_MINIMUM_OPENCL_VERSION 120
#define CL_HPP_ENABLE_EXCEPTIONS
#include <CL/opencl.hpp>
