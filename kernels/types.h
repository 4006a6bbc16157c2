// OpenCL C, not C++: the declarations the kernels share (the build puts it
// after host/stage_formulas.h and before the stages).
// The data the kernels share with the host: the layouts of host/stages.hpp's
// EdgePixel, SearchRequest and SearchResult (all 4-byte fields, no padding;
// host/opencl/backend.cpp asserts the sizes and offsets on its side).
typedef struct {
  int x, y;
  float sx, sy;
  float gx, gy;
  float magnitude;
} EdgePixel;

typedef struct {
  float origin_x, origin_y;
  float dir_x, dir_y;
  float t_min, t_max;
  float gx, gy;
} SearchRequest;

typedef struct {
  int count;
  float mean_t;
  float variance;
} SearchResult;

static inline int clamp_index(int v, int n) { return v < 0 ? 0 : (v >= n ? n - 1 : v); }

// PIXELS_PER_ITEM (a build option: the device's native int vector width, 1 on
// most GPUs): a work-item of a per-pixel kernel takes that many pixels of a
// row, as one vector where they are away from the borders.
#if PIXELS_PER_ITEM > 1
#define CAT_(a, b) a##b
#define CAT(a, b) CAT_(a, b)
#define intV CAT(int, PIXELS_PER_ITEM)
#define floatV CAT(float, PIXELS_PER_ITEM)
#define convert_floatV CAT(convert_float, PIXELS_PER_ITEM)
#define ushortV CAT(ushort, PIXELS_PER_ITEM)
#define ucharV CAT(uchar, PIXELS_PER_ITEM)
#define vloadV CAT(vload, PIXELS_PER_ITEM)
#define vstoreV CAT(vstore, PIXELS_PER_ITEM)
#define convert_intV CAT(convert_int, PIXELS_PER_ITEM)
#define convert_ushortV CAT(convert_ushort, PIXELS_PER_ITEM)
#define convert_ucharV CAT(convert_uchar, PIXELS_PER_ITEM)
__constant int kLane[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
#endif
