#include "simd/search.hpp"

#include "stages/threads.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "simd/lanes.hpp"
#include "stages/candidates.hpp"

namespace thinobs::simd {
inline namespace THINOBS_SIMD_ISA {

namespace {

// Requests are taken a block at a time: walked one by one into a list of
// candidates, whose checks and positions then fill whole lane groups, and
// whose sums run a request a lane.
constexpr std::size_t kBlock = 32;

// Steps of a request with t_max >= t_min: t_min, t_min + 1, ... up to t_max.
int steps_of(const SearchRequest& r) { return static_cast<int>(std::floor(r.t_max - r.t_min)) + 1; }

// The pixel p(t) rounded half up, as ref::segment_pixels computes it (no fused
// multiply-add anywhere: the build says -ffp-contract=off).
void pixel_at(const SearchRequest& r, FloatLanes t, Lanes& x, Lanes& y) {
  const FloatLanes half(0.5f);
  x = xsimd::batch_cast<std::int32_t>(xsimd::floor(FloatLanes(r.origin_x) + t * FloatLanes(r.dir_x) + half));
  y = xsimd::batch_cast<std::int32_t>(xsimd::floor(FloatLanes(r.origin_y) + t * FloatLanes(r.dir_y) + half));
}

// The walks' copy of the bits, in tiles of 16 x 16 pixels (8 words of 32,
// two rows a word), with a margin of one tile around the image. A lane group
// of up to 16 steps moves at most 16 pixels along each axis, so its pixels
// lie in 2 x 2 tiles: two rows of two neighbouring tiles, 16 words each, that
// AVX-512 loads as two vectors and picks from with one permute, where a
// gather (about 5 ns on this machine, whatever its lanes) cost half the walk.
// Other instruction sets gather from the same tiles.
struct TileLayout {
  static constexpr int kShift = 4, kSide = 1 << kShift, kWords = kSide * kSide / 32;
  static_assert(kLanes <= kSide, "a lane group's steps stay within two tiles along each axis");
  std::int32_t columns, rows;  // tiles, the margin included
  TileLayout(int W, int H) : columns((W + kSide - 1) / kSide + 2), rows((H + kSide - 1) / kSide + 2) {}
  std::size_t words() const { return static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows) * kWords; }
  // The first word of tile (tx, ty), -1 <= tx, ty (the margin).
  template <class Int>
  Int tile(const Int& tx, const Int& ty) const {
    return ((ty + Int(1)) * Int(columns) + tx + Int(1)) * Int(kWords);
  }
  // The tile of a column or row.
  template <class Int>
  static Int of(const Int& v) {
    return v >> kShift;
  }
  template <class Int>
  Int word_in_tile(const Int& y) const {
    return (y & Int(kSide - 1)) >> 1;
  }
  template <class Int>
  Int bit(const Int& x, const Int& y) const {
    return (y & Int(1)) * Int(kSide) + (x & Int(kSide - 1));
  }
  template <class Int>
  Int word(const Int& x, const Int& y) const {
    return tile(of(x), of(y)) + word_in_tile(y);
  }
};

// The tile words of a lane group's pixels (any word where `visit` is false).
// Steps go right when `right`, down when `down`.
Lanes group_words(const TileLayout& tiles, const std::uint32_t* words, const Lanes& x, const Lanes& y,
                  const xsimd::batch_bool<std::int32_t>& visit, bool right, bool down) {
#if XSIMD_WITH_AVX512F
  // The 2 x 2 tiles from the first step's on (clamped into the margin: then
  // every step is outside the image along that axis). Far along a line, where
  // floats are over a pixel apart, steps can leave them: those groups gather.
  const std::int32_t tx0 = std::clamp(TileLayout::of(x.get(0)) - (right ? 0 : 1), -1, tiles.columns - 3),
                     ty0 = std::clamp(TileLayout::of(y.get(0)) - (down ? 0 : 1), -1, tiles.rows - 3);
  const Lanes dx = TileLayout::of(x) - Lanes(tx0), dy = TileLayout::of(y) - Lanes(ty0);
  if (!xsimd::any(visit && ((dx | dy) & Lanes(~1)) != Lanes(0))) {
    const std::uint32_t* top = words + tiles.tile(tx0, ty0);
    const __m512i upper = _mm512_loadu_si512(top), lower = _mm512_loadu_si512(top + tiles.columns * TileLayout::kWords);
    // Words 0-15 the upper vector's (two tiles of 8), 16-31 the lower's.
    const Lanes pick = dy * Lanes(2 * TileLayout::kWords) + dx * Lanes(TileLayout::kWords) + tiles.word_in_tile(y);
    return _mm512_permutex2var_epi32(upper, pick, lower);
  }
#else
  (void)right, (void)down;
#endif
  return simd::gather(reinterpret_cast<const std::int32_t*>(words), xsimd::select(visit, tiles.word(x, y), Lanes(0)));
}

// One bit a pixel where the map has an edge, and before each word of 32 the
// number of edges in the words before it. With the edges in raster order
// (EdgeMap's contract, checked here) an edge's index is its rank among the
// bits; otherwise (a map made by hand) the index map says it.
bool mark_edges(const EdgeMap& map, SearchWorkspace& ws) {
  const int W = map.mask.cols;
  const std::size_t words = static_cast<std::size_t>(W) * static_cast<std::size_t>(map.mask.rows) / 32 + 1;
  const TileLayout tiles(W, map.mask.rows);
  ws.edge_bits.assign(words, 0u);
  ws.tile_bits.assign(tiles.words(), 0u);
  ws.edges_before.resize(words);
  bool raster_order = true;
  std::size_t last = 0;
  for (std::size_t i = 0; i < map.edges.size(); ++i) {
    const std::int32_t x = map.edges[i].x, y = map.edges[i].y;
    const std::size_t at = static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
    raster_order = raster_order && (i == 0 || at > last);
    last = at;
    ws.edge_bits[at / 32] |= 1u << (at % 32);
    ws.tile_bits[static_cast<std::size_t>(tiles.word(x, y))] |= 1u << tiles.bit(x, y);
  }
  std::int32_t before = 0;
  for (std::size_t w = 0; w < words; ++w) {
    ws.edges_before[w] = before;
    before += __builtin_popcount(ws.edge_bits[w]);
  }
  return raster_order;
}

// What the walks read of the target map.
struct Targets {
  const SearchWorkspace& ws;
  const int* index;  // the index map, for maps not in raster order
  const EdgePixel* edges;
  bool by_rank;  // the edge list is in raster order: an edge's index is its rank among the bits
  FloatLanes lane_steps;
  std::int32_t edge_at(std::int32_t at) const { return by_rank ? rank(at) : index[at]; }
  // A candidate found: its edge is fetched while the block's other walks run
  // (the list is over a megabyte at 1280x720, and the checks gather from it).
  void add(std::int32_t e, std::int32_t request, SearchCandidates& c) const {
    __builtin_prefetch(edges + e);
    c.add(e, request);
  }
  // Edges at pixels before `at` (raster order).
  std::int32_t rank(std::int32_t at) const {
    const std::uint32_t earlier = ws.edge_bits[at >> 5] & ((1u << (at & 31)) - 1u);
    return ws.edges_before[at >> 5] + __builtin_popcount(earlier);
  }
};

// The general walk: a lane group of steps at a time, the bits gathered, the
// pixels found appended without a branch; then the candidates go into `c` as
// the edges' indices.
void walk(const SearchRequest& r, int W, int H, const Targets& targets, std::size_t i, SearchCandidates& c) {
  const std::uint32_t* words = targets.ws.tile_bits.data();
  const TileLayout tiles(W, H);
  const bool right = r.dir_x >= 0, down = r.dir_y >= 0;
  const int steps_total = steps_of(r);
  // The pixels of the lane group before; none before step 0 (INT_MIN: a cast's
  // out-of-range value, never inside the image).
  constexpr std::int32_t kSign = std::numeric_limits<std::int32_t>::min();
  const Lanes sign(kSign), W_biased(W ^ kSign), H_biased(H ^ kSign);
  Lanes px = sign, py = sign;
  // The pixels found, each replaced by its edge after the walk (room: SearchCandidates::reset).
  std::int32_t* found = c.edge.data() + c.count;
  std::size_t n = 0;
  for (int k0 = 0; k0 < steps_total; k0 += kLanes) {
    // Step k visits p(t_min + k); it is skipped outside the image or on the pixel of step k - 1.
    const FloatLanes k = FloatLanes(static_cast<float>(k0)) + targets.lane_steps;
    Lanes x, y;
    pixel_at(r, FloatLanes(r.t_min) + k, x, y);
    const Lanes step = xsimd::batch_cast<std::int32_t>(k);
    // 0 <= x < W as one signed comparison of the values with their sign bit flipped.
    const auto inside = ((x ^ sign) < W_biased) && ((y ^ sign) < H_biased) && (step < Lanes(steps_total));
    const auto repeat = (x == shift_in(x, px)) && (y == shift_in(y, py));
    px = x, py = y;
    const auto visit = inside && !repeat;
    const Lanes word = group_words(tiles, words, x, y, visit, right, down);
    const unsigned bits = lane_bits(visit && ((word >> tiles.bit(x, y)) & Lanes(1)) != Lanes(0));
    n += static_cast<std::size_t>(append_lanes(found + n, y * Lanes(W) + x, bits));
  }
  for (std::size_t j = 0; j < n; ++j) targets.add(targets.edge_at(found[j]), static_cast<std::int32_t>(i), c);
}

// A stereo request (along a row, one pixel a step): when its steps' pixels
// are one run of consecutive pixels (what rounding nearly always gives, and
// is checked), its candidates are a run of ranks, no walk. False: walk.
bool along_row(const SearchRequest& r, int W, int H, const Targets& targets, std::size_t i, SearchCandidates& c) {
  if (r.dir_y != 0.0f || (r.dir_x != 1.0f && r.dir_x != -1.0f)) return false;
  const int steps_total = steps_of(r);
  const std::int32_t dx = r.dir_x > 0 ? 1 : -1;
  Lanes x, y, x0, y0;
  pixel_at(r, FloatLanes(r.t_min), x0, y0);
  const std::int32_t first_x = x0.get(0), row = y0.get(0);
  for (int k0 = 0; k0 < steps_total; k0 += kLanes) {
    const FloatLanes k = FloatLanes(static_cast<float>(k0)) + targets.lane_steps;
    pixel_at(r, FloatLanes(r.t_min) + k, x, y);
    const Lanes step = xsimd::batch_cast<std::int32_t>(k);
    if (!xsimd::all(step >= Lanes(steps_total) || (x == Lanes(first_x) + step * Lanes(dx) && y == Lanes(row))))
      return false;
  }
  if (row < 0 || row >= H) return true;
  const std::int32_t last_x = first_x + (steps_total - 1) * dx;
  const std::int32_t lo = std::max(0, std::min(first_x, last_x)), hi = std::min(W - 1, std::max(first_x, last_x));
  if (lo > hi) return true;
  const std::int32_t begin = targets.rank(row * W + lo), end = targets.rank(row * W + hi + 1);
  for (std::int32_t k = 0; k < end - begin; ++k) c.add(dx > 0 ? begin + k : end - 1 - k, static_cast<std::int32_t>(i));
  return true;
}

// A field of the structs in `base` at `index`, on lanes (the structs hold
// 4-byte fields only).
template <class Struct>
FloatLanes gather_field(const Struct* base, const Lanes& index, std::size_t field_offset) {
  static_assert(sizeof(Struct) % 4 == 0, "whole 4-byte fields");
  const auto* words = reinterpret_cast<const float*>(base);
  return simd::gather(words, index * Lanes(static_cast<std::int32_t>(sizeof(Struct) / 4)) +
                                 Lanes(static_cast<std::int32_t>(field_offset / 4)));
}

void check_candidates(const EdgeMap& target, const std::vector<SearchRequest>& requests,
                      const CandidateCheck& check, SearchCandidates& c) {
  const std::size_t n = c.count;  // padded to whole lane groups with copies of the last one
  for (std::size_t j = n; j % kLanes; ++j) c.edge[j] = c.edge[n - 1], c.request[j] = c.request[n - 1];
  const EdgePixel* edges = target.edges.data();
  const SearchRequest* rs = requests.data();
  for (std::size_t j = 0; j < n; j += kLanes) {
    const Lanes e = Lanes::load_unaligned(c.edge.data() + j), q = Lanes::load_unaligned(c.request.data() + j);
    const FloatLanes cgx = gather_field(edges, e, offsetof(EdgePixel, gx)),
                     cgy = gather_field(edges, e, offsetof(EdgePixel, gy));
    const FloatLanes qgx = gather_field(rs, q, offsetof(SearchRequest, gx)),
                     qgy = gather_field(rs, q, offsetof(SearchRequest, gy));
    const auto passes = formulas::gradients_match<FloatLanes>(qgx, qgy, cgx, cgy, check.ratio2(), check.cos_max2());
    const FloatLanes t = formulas::position_on_line<FloatLanes>(
        gather_field(rs, q, offsetof(SearchRequest, origin_x)), gather_field(rs, q, offsetof(SearchRequest, origin_y)),
        gather_field(rs, q, offsetof(SearchRequest, dir_x)), gather_field(rs, q, offsetof(SearchRequest, dir_y)),
        gather_field(edges, e, offsetof(EdgePixel, sx)), gather_field(edges, e, offsetof(EdgePixel, sy)), cgx, cgy);
    t.store_unaligned(c.position.data() + j);
    xsimd::select(passes, FloatLanes(1.0f), FloatLanes(0.0f)).store_unaligned(c.passes.data() + j);
  }
}

// Each request's candidates summed in the order found, a lane per request
// (formulas::summary_add on lanes: the bits of the scalar sum).
void summarise(const SearchCandidates& c, std::size_t first, std::size_t last, std::vector<SearchResult>& out) {
  alignas(64) std::int32_t start[kBlock + kLanes] = {}, count[kBlock + kLanes] = {};
  for (std::size_t j = 0; j < c.count; ++j) ++count[static_cast<std::size_t>(c.request[j]) - first];
  for (std::size_t q = 1; q < last - first; ++q) start[q] = start[q - 1] + count[q - 1];
  alignas(64) float n[kLanes], mean[kLanes], m2[kLanes];
  for (std::size_t g = 0; g < last - first; g += kLanes) {
    const Lanes from = Lanes::load_aligned(start + g), how_many = Lanes::load_aligned(count + g);
    FloatLanes sum_n(0.0f), sum_mean(0.0f), sum_m2(0.0f);
    const std::int32_t most = *std::max_element(count + g, count + g + kLanes);
    const FloatLanes how_many_f = xsimd::batch_cast<float>(how_many);
    for (std::int32_t k = 0; k < most; ++k) {
      const Lanes at = xsimd::select(Lanes(k) < how_many, from + Lanes(k), Lanes(0));
      const auto use =
          (FloatLanes(static_cast<float>(k)) < how_many_f) && (simd::gather(c.passes.data(), at) != FloatLanes(0.0f));
      FloatLanes next_n = sum_n, next_mean = sum_mean, next_m2 = sum_m2;
      formulas::summary_add(&next_n, &next_mean, &next_m2, simd::gather(c.position.data(), at));
      sum_n = xsimd::select(use, next_n, sum_n), sum_mean = xsimd::select(use, next_mean, sum_mean),
      sum_m2 = xsimd::select(use, next_m2, sum_m2);
    }
    sum_n.store_aligned(n), sum_mean.store_aligned(mean), sum_m2.store_aligned(m2);
    for (std::size_t q = g; q < std::min(last - first, g + kLanes); ++q)
      out[first + q] = CandidateSummary(n[q - g], mean[q - g], m2[q - g]).result();
  }
}

// The first K candidates of each request that passed, in the order found.
void list_positions(const SearchCandidates& c, std::size_t first, std::size_t K, float* listed) {
  alignas(64) std::int32_t taken[kBlock] = {};
  for (std::size_t j = 0; j < c.count; ++j) {
    if (c.passes[j] == 0.0f) continue;
    const std::size_t q = static_cast<std::size_t>(c.request[j]);
    std::int32_t& k = taken[q - first];
    if (static_cast<std::size_t>(k) < K) listed[q * K + static_cast<std::size_t>(k)] = c.position[j];
    ++k;
  }
}

}  // namespace

void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
            std::vector<SearchResult>& out, SearchWorkspace& ws, std::vector<float>* listed) {
  const int W = target.mask.cols, H = target.mask.rows;
  out.resize(requests.size());
  const bool by_rank = mark_edges(target, ws);
  alignas(64) float steps[kLanes];
  for (int k = 0; k < kLanes; ++k) steps[k] = static_cast<float>(k);
  const Targets targets{ws, target.index.ptr<int>(0), target.edges.data(), by_rank, FloatLanes::load_aligned(steps)};
  const CandidateCheck check(params);
  const std::size_t blocks = (requests.size() + kBlock - 1) / kBlock;
  const std::size_t K = static_cast<std::size_t>(std::max(0, params.max_listed));
  if (K) listed->resize(requests.size() * K);
  const int band_rows = 1 + 2 * std::max(0, params.row_band);
  ws.candidates.resize(static_cast<std::size_t>(max_threads()));

#pragma omp parallel
  {
    SearchCandidates& c = ws.candidates[static_cast<std::size_t>(thread_number())].value;
#pragma omp for schedule(dynamic, 2)
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t first = b * kBlock, last = std::min(requests.size(), first + kBlock);
      // A step finds at most one candidate, and a line meets at most W + H
      // pixels (its x and y are monotone along it); room to pad the last lane group.
      std::size_t most = kLanes;
      for (std::size_t i = first; i < last; ++i)
        if (requests[i].t_max >= requests[i].t_min)
          most += static_cast<std::size_t>(std::clamp(steps_of(requests[i]), 0, W + H)) *
                  static_cast<std::size_t>(along_a_row(requests[i]) ? band_rows : 1);
      c.reset(most);
      for (std::size_t i = first; i < last; ++i) {
        const SearchRequest& r = requests[i];
        if (!(r.t_max >= r.t_min)) continue;
        const int rows = along_a_row(r) ? band_rows : 1;
        for (int j = 0; j < rows; ++j) {
          SearchRequest walked = r;  // the band's row j; the checks and positions take the request itself
          walked.origin_y += static_cast<float>(band_row_offset(j));
          if (!(by_rank && along_row(walked, W, H, targets, i, c))) walk(walked, W, H, targets, i, c);
        }
      }
      if (c.count) check_candidates(target, requests, check, c);
      summarise(c, first, last, out);
      if (K) list_positions(c, first, K, listed->data());
    }
  }
}

}  // namespace THINOBS_SIMD_ISA
}  // namespace thinobs::simd
