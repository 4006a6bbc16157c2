// Stage 3, search (ref/search.cpp is the meaning): one work-item a request
// walks its segment at unit steps, each pixel once, and summarises the edges
// on it that pass the candidate check (stages/formulas.h). On a CPU
// (PIXELS_PER_ITEM > 1) the steps are taken a vector at a time: positions,
// rounding, bounds and repeats on lanes, the candidates then in step order.
// A stereo request along a row, into a map whose edge list is in raster
// order, takes the run of the list between its segment's ends instead; with
// a row band it does so for each row of the band (SearchParams::row_band).

// A request's candidates so far: their count, mean and spread, and the
// first `listed_room` positions.
typedef struct {
  float n, mean, m2;
  __global float* listed;
  int listed_room;
} Summary;

static inline ALWAYS_INLINE void consider_edge(__global const EdgePixel* edges, int e, const SearchRequest* r,
                                               float ratio2, float cos_max2, Summary* s) {
  const EdgePixel c = edges[e];
  if (gradients_match(r->gx, r->gy, c.gx, c.gy, ratio2, cos_max2)) {
    const float t = position_on_line(r->origin_x, r->origin_y, r->dir_x, r->dir_y, c.sx, c.sy, c.gx, c.gy);
    const int k = (int)s->n;
    if (k < s->listed_room) s->listed[k] = t;
    summary_add(&s->n, &s->mean, &s->m2, t);
  }
}

// Where the walk finds the target map's edges. With its list in raster
// order (every map the edges kernels made) a 32nd of the index map's bytes
// does: one bit a pixel (edges.cl's row_bits), an edge's index its rank
// among them, and the bits along an epipolar line stay in cache where the
// index map's rows would not.
typedef struct {
  __global const int* index;   // the index map (a list not in raster order)
  __global const uint* bits;   // else rows of `words` words of 32 pixels' bits
  __global const int* before;  // and the edges before each word
  int W, words, raster_order;
} Target;

// The edges at pixels before (x, y) in raster order.
static inline int edges_before(const Target* t, int x, int y) {
  const int w = y * t->words + (x >> 5);
  return t->before[w] + (int)popcount(t->bits[w] & ((1u << (x & 31)) - 1u));
}

static inline int edge_at(const Target* t, int x, int y) {
  if (!t->raster_order) return t->index[y * t->W + x];
  const int w = y * t->words + (x >> 5);
  return (t->bits[w] >> (x & 31)) & 1u ? edges_before(t, x, y) : -1;
}

static inline void consider(const Target* t, __global const EdgePixel* edges, int x, int y, const SearchRequest* r,
                            float ratio2, float cos_max2, Summary* s) {
  const int e = edge_at(t, x, y);
  if (e >= 0) consider_edge(edges, e, r, ratio2, cos_max2, s);
}

// A request along a row (direction exactly (1, 0) or (-1, 0)) whose steps'
// pixels are one run of consecutive pixels, which rounding nearly always
// gives and which is checked here: its edges are a run of the raster-order
// list, the ranks of the segment's ends apart. 0: not such a request, walk
// it. `w` gives the pixels (a row of the band), `r` the checks and positions.
static inline int along_row(const Target* t, __global const EdgePixel* edges, int W, int H, const SearchRequest* w,
                            const SearchRequest* r, int steps, float ratio2, float cos_max2, Summary* s) {
  if (w->dir_y != 0.0f || (w->dir_x != 1.0f && w->dir_x != -1.0f)) return 0;
  const int dx = w->dir_x > 0.0f ? 1 : -1;
  const int x0 = (int)floor(w->origin_x + w->t_min * w->dir_x + 0.5f);
  const int y = (int)floor(w->origin_y + w->t_min * w->dir_y + 0.5f); /* t * 0: the same row at every step */
#if PIXELS_PER_ITEM > 1
  const intV lane = vloadV(0, kLane);
  for (int k0 = 0; k0 < steps; k0 += PIXELS_PER_ITEM) {
    const intV step = (intV)(k0) + lane;
    const floatV t = (floatV)(w->t_min) + convert_floatV(step);
    const intV x = convert_intV(floor((floatV)(w->origin_x) + t * (floatV)(w->dir_x) + (floatV)(0.5f)));
    if (any((step < steps) & (x != (intV)(x0) + step * (intV)(dx)))) return 0;
  }
#else
  for (int k = 1; k < steps; ++k)
    if ((int)floor(w->origin_x + (w->t_min + (float)k) * w->dir_x + 0.5f) != x0 + k * dx) return 0;
#endif
  if (y < 0 || y >= H) return 1;
  const int x1 = x0 + (steps - 1) * dx;
  const int lo = max(0, min(x0, x1)), hi = min(W - 1, max(x0, x1));
  if (lo > hi) return 1;
  // The run's ends by rank, without a scan of the row: the first edge at or
  // after lo, the last at or before hi (empty when last < first).
  const int at_hi = edge_at(t, hi, y);
  const int first = edges_before(t, lo, y), last = at_hi >= 0 ? at_hi : edges_before(t, hi, y) - 1;
  if (dx > 0)
    for (int e = first; e <= last; ++e) consider_edge(edges, e, r, ratio2, cos_max2, s);
  else
    for (int e = last; e >= first; --e) consider_edge(edges, e, r, ratio2, cos_max2, s);
  return 1;
}

// The pixels of `w`'s segment, step by step, each once; the checks and positions take `r`.
static inline void walk(const Target* target, __global const EdgePixel* edges, int W, int H, const SearchRequest* w,
                        const SearchRequest* r, int steps, float ratio2, float cos_max2, Summary* s) {
#if PIXELS_PER_ITEM > 1
  // Step k visits p(t_min + k) rounded half up, unless it is outside the
  // image or the pixel of step k - 1 (a line's pixels never come back).
  const floatV lane = convert_floatV(vloadV(0, kLane));
  for (int k0 = 0; k0 < steps; k0 += PIXELS_PER_ITEM) {
    const floatV k = (floatV)((float)k0) + lane;
    const floatV t = (floatV)(w->t_min) + k, tp = (floatV)(w->t_min) + (k - (floatV)(1.0f));
    const intV x = convert_intV(floor((floatV)(w->origin_x) + t * (floatV)(w->dir_x) + (floatV)(0.5f)));
    const intV y = convert_intV(floor((floatV)(w->origin_y) + t * (floatV)(w->dir_y) + (floatV)(0.5f)));
    const intV px = convert_intV(floor((floatV)(w->origin_x) + tp * (floatV)(w->dir_x) + (floatV)(0.5f)));
    const intV py = convert_intV(floor((floatV)(w->origin_y) + tp * (floatV)(w->dir_y) + (floatV)(0.5f)));
    const intV step = (intV)(k0) + vloadV(0, kLane);
    // The repeat test spelt without a negation: oclgrind 21.10 evaluates
    // LLVM's `xor <N x i1> v, true` (what ~(a & b) becomes) as true.
    const intV visit = (x >= 0) & (y >= 0) & (x < W) & (y < H) & (step < steps) &
                       ((step == 0) | (x != px) | (y != py));
    if (!any(visit)) continue;
    int xs[PIXELS_PER_ITEM], ys[PIXELS_PER_ITEM], vs[PIXELS_PER_ITEM];
    vstoreV(x, 0, xs);
    vstoreV(y, 0, ys);
    vstoreV(visit, 0, vs);
    // The group's edges first, then their checks: the checks' code stays
    // out of the per-lane loop.
    int found[PIXELS_PER_ITEM], n_found = 0;
    for (int j = 0; j < PIXELS_PER_ITEM; ++j) {
      const int e = vs[j] ? edge_at(target, xs[j], ys[j]) : -1;
      found[n_found] = e;
      n_found += e >= 0;
    }
    for (int j = 0; j < n_found; ++j) consider_edge(edges, found[j], r, ratio2, cos_max2, s);
  }
#else
  int last_x = -1, last_y = -1;
  for (int k = 0; k < steps; ++k) {
    const float t = w->t_min + (float)k;
    const int x = (int)floor(w->origin_x + t * w->dir_x + 0.5f);
    const int y = (int)floor(w->origin_y + t * w->dir_y + 0.5f);
    if (x < 0 || y < 0 || x >= W || y >= H) continue;
    if (x == last_x && y == last_y) continue;
    last_x = x;
    last_y = y;
    consider(target, edges, x, y, r, ratio2, cos_max2, s);
  }
#endif
}

__kernel void search_segments(__global const int* index, __global const uint* bits, __global const int* before,
                              __global const EdgePixel* edges, int raster_order, int W, int H,
                              __global const SearchRequest* requests, int n_requests, float ratio2, float cos_max2,
                              int row_band, int max_listed, __global float* listed, __global SearchResult* results) {
  const int i = get_global_id(0);
  if (i >= n_requests) return;
  const SearchRequest r = requests[i];
  Summary s = {0.0f, 0.0f, 0.0f, listed + (size_t)i * (size_t)max_listed, max_listed};
  const int steps = r.t_max >= r.t_min ? (int)floor(r.t_max - r.t_min) + 1 : 0;
  const Target target = {index, bits, before, W, (W + 31) / 32, raster_order};
  const int on_row = r.dir_y == 0.0f && (r.dir_x == 1.0f || r.dir_x == -1.0f);
  const int rows = steps > 0 ? (on_row ? 1 + 2 * row_band : 1) : 0;
  for (int j = 0; j < rows; ++j) {
    SearchRequest w = r;  /* the band's row j: 0, -1, +1, -2, +2, ... (stages/stages.hpp's band_row_offset) */
    w.origin_y += (float)(j % 2 ? -(j + 1) / 2 : j / 2);
    if (!(raster_order && along_row(&target, edges, W, H, &w, &r, steps, ratio2, cos_max2, &s)))
      walk(&target, edges, W, H, &w, &r, steps, ratio2, cos_max2, &s);
  }
  SearchResult out;
  out.count = (int)s.n;
  out.mean_t = out.count > 0 ? s.mean : 0.0f;
  out.variance = out.count > 0 ? THINOBS_DIV(s.m2, s.n) : 0.0f;
  results[i] = out;
}
