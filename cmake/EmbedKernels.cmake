# The OpenCL C of the kernels, embedded in the library as one string: the
# formulas shared with the host first, then the stages. Each file starts with
# a #line so that a device's build log names the file and line. CMake reruns
# when a kernel changes.
function(thinobs_embed_kernels out_cpp)
  set(files stages/formulas.h kernels/types.h kernels/edges.cl kernels/distance.cl kernels/search.cl)
  set(THINOBS_KERNEL_SOURCE "")
  foreach(f IN LISTS files)
    file(READ ${PROJECT_SOURCE_DIR}/${f} text)
    string(APPEND THINOBS_KERNEL_SOURCE "\n#line 1 \"${f}\"\n${text}")
    set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${f})
  endforeach()
  list(JOIN files ", " THINOBS_KERNEL_FILES_TEXT)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/kernel_source.cpp.in ${out_cpp} @ONLY)
endfunction()
