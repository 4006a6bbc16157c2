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
