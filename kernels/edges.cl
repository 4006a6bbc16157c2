// Stage 1, edges (ref/edges.cpp is the meaning): integer Gaussian blurs, DoG
// zero crossings with the gradient's thresholds, hysteresis by tiles repeated
// until stable, and the edge list in raster order. A work-item takes a pixel,
// or PIXELS_PER_ITEM of a row as one vector, except where a row is walked in
// order (counting and listing edges) or a tile flooded (hysteresis on a CPU).
// Build options: BLUR_SHIFT (2 * tap bits - blur bits), PIXELS_PER_ITEM, HYSTERESIS_SERIAL, TILE_W, TILE_H.

// The two Gaussians of the DoG, rows first (replicated borders): a row sum
// is at most 255 * 256, a ushort.
static inline ushort row_sum(__global const uchar* row, int W, int x, __constant int* taps, int radius) {
  int sum = 0;
  for (int k = -radius; k <= radius; ++k) sum += taps[k + radius] * (int)row[clamp_index(x + k, W)];
  return (ushort)sum;
}

__kernel void blur_rows(__global const uchar* grey, int W, int H, __constant int* taps0, int radius0,
                        __constant int* taps1, int radius1, __global ushort* rows0, __global ushort* rows1) {
  const int x0 = get_global_id(0) * PIXELS_PER_ITEM, y = get_global_id(1);
  if (x0 >= W || y >= H) return;
  __global const uchar* row = grey + y * W;
#if PIXELS_PER_ITEM > 1
  if (x0 + PIXELS_PER_ITEM <= W) {
    // The taps are symmetric: the pixels at -k and +k share a multiplication.
    const intV centre = grey_row_vector(row, x0, W);
    intV sum0 = taps0[radius0] * centre, sum1 = taps1[radius1] * centre;
    for (int k = 1; k <= max(radius0, radius1); ++k) {
      const intV pair = grey_row_vector(row, x0 - k, W) + grey_row_vector(row, x0 + k, W);
      if (k <= radius0) sum0 += taps0[radius0 + k] * pair;
      if (k <= radius1) sum1 += taps1[radius1 + k] * pair;
    }
    STORE_V(ushortV, convert_ushortV(sum0), rows0, y * W + x0);
    STORE_V(ushortV, convert_ushortV(sum1), rows1, y * W + x0);
    return;
  }
#endif
  for (int x = x0; x < min(W, x0 + PIXELS_PER_ITEM); ++x) {
    rows0[y * W + x] = row_sum(row, W, x, taps0, radius0);
    rows1[y * W + x] = row_sum(row, W, x, taps1, radius1);
  }
}

// Then columns, rounded half up to 1/16 grey level.
static inline ushort column_sum(__global const ushort* rows, int W, int H, int x, int y, __constant int* taps,
                                int radius) {
  int sum = 0;
  for (int k = -radius; k <= radius; ++k) sum += taps[k + radius] * (int)rows[clamp_index(y + k, H) * W + x];
  return (ushort)((sum + (1 << (BLUR_SHIFT - 1))) >> BLUR_SHIFT);
}

#if PIXELS_PER_ITEM > 1
static inline void column_sums(__global const ushort* rows, int W, int H, int x0, int y, __constant int* taps,
                               int radius, __global ushort* blurred) {
  intV sum = taps[radius] * convert_intV(vloadV(0, rows + y * W + x0));
  for (int k = 1; k <= radius; ++k)  // symmetric taps, as in the rows
    sum += taps[radius + k] * (convert_intV(vloadV(0, rows + clamp_index(y - k, H) * W + x0)) +
                               convert_intV(vloadV(0, rows + clamp_index(y + k, H) * W + x0)));
  STORE_V(ushortV, convert_ushortV((sum + (1 << (BLUR_SHIFT - 1))) >> BLUR_SHIFT), blurred, y * W + x0);
}
#endif

__kernel void blur_columns(__global const ushort* rows0, __global const ushort* rows1, int W, int H,
                           __constant int* taps0, int radius0, __constant int* taps1, int radius1,
                           __global ushort* b0, __global ushort* b1) {
  const int x0 = get_global_id(0) * PIXELS_PER_ITEM, y = get_global_id(1);
  if (x0 >= W || y >= H) return;
#if PIXELS_PER_ITEM > 1
  if (x0 + PIXELS_PER_ITEM <= W) {
    column_sums(rows0, W, H, x0, y, taps0, radius0, b0);
    column_sums(rows1, W, H, x0, y, taps1, radius1, b1);
    return;
  }
#endif
  for (int x = x0; x < min(W, x0 + PIXELS_PER_ITEM); ++x) {
    b0[y * W + x] = column_sum(rows0, W, H, x, y, taps0, radius0);
    b1[y * W + x] = column_sum(rows1, W, H, x, y, taps1, radius1);
  }
}

#if PIXELS_PER_ITEM > 1
// CPUs: both passes at once, a work-item a strip PIXELS_PER_ITEM wide down
// the whole image. The rows' sums roll through a ring of the last
// 2 * MAX_BLUR_RADIUS + 1 rows (replicated borders: the rows above and below
// are the first's and the last's), so the row pass is never written out and
// read back. The host takes this kernel when both radii fit the ring, and
// hands it the image padded (`pitch` bytes a row): MAX_BLUR_RADIUS replicated
// pixels left of each row and enough right of it for the last strip's
// vectors, so no load needs a clamp.
// The row sums are ushorts, half the lanes' width of ints: a sum is at most
// 255 * 256 (the taps sum to 256), and unsigned arithmetic wraps, so a
// partial sum past 65535 still ends at the exact total.
#define BLUR_RING (2 * MAX_BLUR_RADIUS + 1)
static inline int ring_slot(int y) { return (y + MAX_BLUR_RADIUS) % BLUR_RING; }
static inline ushortV ring_column_sum(const ushortV* ring, int y, __constant int* taps, int radius) {
  intV sum = taps[radius] * convert_intV(ring[ring_slot(y)]);
  for (int k = 1; k <= radius; ++k)
    sum += taps[radius + k] * (convert_intV(ring[ring_slot(y - k)]) + convert_intV(ring[ring_slot(y + k)]));
  return convert_ushortV((sum + (1 << (BLUR_SHIFT - 1))) >> BLUR_SHIFT);
}
// The first n pixels of a strip's row (all of them but in the last strip).
static inline void store_strip(ushortV v, __global ushort* out, int i, int n) {
  if (n == PIXELS_PER_ITEM) {
    STORE_V(ushortV, v, out, i);
    return;
  }
  ushort lanes[PIXELS_PER_ITEM];
  vstoreV(v, 0, lanes);
  for (int j = 0; j < n; ++j) out[i + j] = lanes[j];
}

__kernel void blur_strips(__global const uchar* padded, int pitch, int W, int H, __constant int* taps0, int radius0,
                          __constant int* taps1, int radius1, __global ushort* b0, __global ushort* b1) {
  const int x0 = get_global_id(0) * PIXELS_PER_ITEM;
  if (x0 >= W) return;
  const int n = min(PIXELS_PER_ITEM, W - x0);
  ushortV ring0[BLUR_RING], ring1[BLUR_RING];
  const int reach = max(radius0, radius1);
  for (int y = -reach; y < H + reach; ++y) {
    __global const uchar* row = padded + clamp_index(y, H) * pitch + MAX_BLUR_RADIUS + x0;
    const ushortV centre = convert_ushortV(vloadV(0, row));
    ushortV sum0 = (ushort)taps0[radius0] * centre, sum1 = (ushort)taps1[radius1] * centre;
    for (int k = 1; k <= reach; ++k) {
      const ushortV pair = convert_ushortV(vloadV(0, row - k)) + convert_ushortV(vloadV(0, row + k));
      if (k <= radius0) sum0 += (ushort)taps0[radius0 + k] * pair;
      if (k <= radius1) sum1 += (ushort)taps1[radius1 + k] * pair;
    }
    ring0[ring_slot(y)] = sum0;
    ring1[ring_slot(y)] = sum1;
    const int out = y - reach;  // the rows out - reach .. out + reach are in the ring now
    if (out < 0) continue;
    store_strip(ring_column_sum(ring0, out, taps0, radius0), b0, out * W + x0, n);
    store_strip(ring_column_sum(ring1, out, taps1, radius1), b1, out * W + x0, n);
  }
}
#endif

static inline int dog_at(__global const ushort* b0, __global const ushort* b1, int i) { return (int)b1[i] - (int)b0[i]; }

// A zero crossing lies between two 4-neighbours of opposite DoG sign (zero
// counts as positive); the pixel nearer to zero takes it, the left or upper
// one on a tie. level: 0 nothing, 1 weak, 2 strong; the strong ones start the
// hysteresis mask. crossings: 0 none, 1 a crossing, 3 one whose level a thin
// structure's boost could raise (stages/formulas.h): boost_lines walks those.
static inline void classify_pixel(__global const ushort* b0, __global const ushort* b1, int W, int H, int high_sq,
                                  int low_sq, int boost_floor_sq, int x, int y, __global uchar* level,
                                  __global uchar* mask, __global uchar* crossings) {
  const int i = y * W + x;
  const int d = dog_at(b0, b1, i), ad = abs(d);
  const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
  int crossing = 0;
  for (int k = 0; k < 4; ++k) {
    if (nx[k] < 0 || ny[k] < 0 || nx[k] >= W || ny[k] >= H) continue;
    const int e = dog_at(b0, b1, ny[k] * W + nx[k]);
    if ((d >= 0) == (e >= 0)) continue;
    const int first = k == 1 || k == 3;
    crossing |= ad < abs(e) || (ad == abs(e) && first);
  }
  uchar l = 0, c = 0;
  if (crossing) {
    const int gx = (int)b0[y * W + clamp_index(x + 1, W)] - (int)b0[y * W + clamp_index(x - 1, W)];
    const int gy = (int)b0[clamp_index(y + 1, H) * W + x] - (int)b0[clamp_index(y - 1, H) * W + x];
    const int m2 = gx * gx + gy * gy;
    l = m2 >= high_sq ? 2 : (m2 >= low_sq ? 1 : 0);
    c = m2 < high_sq && m2 * THINOBS_LINE_BOOST_SQ >= low_sq && m2 >= boost_floor_sq ? 3 : 1;
  }
  level[i] = l;
  mask[i] = l == 2 ? 255 : 0;
  crossings[i] = c;
}

#if PIXELS_PER_ITEM > 1
static inline intV dog_v(__global const ushort* b0, __global const ushort* b1, int i) {
  return convert_intV(vloadV(0, b1 + i)) - convert_intV(vloadV(0, b0 + i));
}
// A neighbour on the other side of zero, and this pixel the nearer to zero (or as near, when it is the first of the pair).
static inline intV takes_crossing(intV d, intV e, int first) {
  // |d| as max(d, -d): PoCL 3.1 makes abs() of an int vector half-width
  // instructions and shuffles (docs/OPENCL.md).
  const intV ad = max(d, -d), ae = max(e, -e);
  return ((d >= 0) ^ (e >= 0)) & (first ? ad <= ae : ad < ae);
}
#endif

__kernel void classify(__global const ushort* b0, __global const ushort* b1, int W, int H, int high_sq, int low_sq,
                       int boost_floor_sq, __global uchar* level, __global uchar* mask, __global uchar* crossings) {
  const int x0 = get_global_id(0) * PIXELS_PER_ITEM, y = get_global_id(1);
  if (x0 >= W || y >= H) return;
#if PIXELS_PER_ITEM > 1
  if (x0 + PIXELS_PER_ITEM <= W) {
    // Beside the image's left and right ends a pixel's neighbour is itself
    // (no crossing; the gradient's clamp).
    const int row = y * W, up = clamp_index(y - 1, H) * W, down = clamp_index(y + 1, H) * W, i = row + x0;
    const intV d = dog_v(b0, b1, i);
    const intV left0 = blur_row_vector(b0 + row, x0 - 1, W), right0 = blur_row_vector(b0 + row, x0 + 1, W);
    intV crossing = takes_crossing(d, blur_row_vector(b1 + row, x0 - 1, W) - left0, 0) |
                    takes_crossing(d, blur_row_vector(b1 + row, x0 + 1, W) - right0, 1);
    if (y > 0) crossing |= takes_crossing(d, dog_v(b0, b1, up + x0), 0);
    if (y + 1 < H) crossing |= takes_crossing(d, dog_v(b0, b1, down + x0), 1);
    const intV gx = right0 - left0;
    const intV gy = convert_intV(vloadV(0, b0 + down + x0)) - convert_intV(vloadV(0, b0 + up + x0));
    const intV m2 = gx * gx + gy * gy;
    const intV l = crossing & select(select((intV)(0), (intV)(1), m2 >= low_sq), (intV)(2), m2 >= high_sq);
    STORE_V(ucharV, convert_ucharV(l), level, i);
    STORE_V(ucharV, convert_ucharV(select((intV)(0), (intV)(255), l == 2)), mask, i);
    const intV raisable = crossing & (m2 < (intV)(high_sq)) & (m2 * (intV)(THINOBS_LINE_BOOST_SQ) >= (intV)(low_sq)) &
                          (m2 >= (intV)(boost_floor_sq));
    STORE_V(ucharV, convert_ucharV((crossing & (intV)(1)) | (raisable & (intV)(2))), crossings, i);
    return;
  }
#endif
  for (int x = x0; x < min(W, x0 + PIXELS_PER_ITEM); ++x)
    classify_pixel(b0, b1, W, H, high_sq, low_sq, boost_floor_sq, x, y, level, mask, crossings);
}

// Bit k set where byte k of a comparison's result (a char vector: -1 or 0
// a byte) is set: each 32-bit word's four bytes, masked to 0/1, gathered
// into its top nibble by one multiply (their products land on distinct
// bits, without carries). Whole words, no vector halves: oclgrind counts a
// half (a shuffle with an undefined operand) as an uninitialised value.
static inline uint bits_of_4(uint w) { return ((w & 0x01010101u) * 0x01020408u) >> 24; }
#ifdef __ENDIAN_LITTLE__
static inline uint bits_of_16(char16 on) {
  const uint4 w = as_uint4(on);
  return bits_of_4(w.x) | bits_of_4(w.y) << 4 | bits_of_4(w.z) << 8 | bits_of_4(w.w) << 12;
}
#if PIXELS_PER_ITEM == 16
#define lane_bits bits_of_16
#elif PIXELS_PER_ITEM == 8
static inline uint lane_bits(char8 on) { return bits_of_4(as_uint2(on).x) | bits_of_4(as_uint2(on).y) << 4; }
#elif PIXELS_PER_ITEM == 4
static inline uint lane_bits(char4 on) { return bits_of_4(as_uint(on)); }
#elif PIXELS_PER_ITEM == 2
static inline uint lane_bits(char2 on) { return bits_of_4(as_ushort(on)); }
#endif
#else  // big-endian: byte by byte
static inline uint bits_of_16(char16 on) {
  char b[16];
  vstore16(on, 0, b);
  uint bits = 0;
  for (int k = 0; k < 16; ++k) bits |= (uint)(b[k] != 0) << k;
  return bits;
}
#if PIXELS_PER_ITEM > 1
static inline uint lane_bits(charV on) {
  char b[PIXELS_PER_ITEM];
  vstoreV(on, 0, b);
  uint bits = 0;
  for (int k = 0; k < PIXELS_PER_ITEM; ++k) bits |= (uint)(b[k] != 0) << k;
  return bits;
}
#endif
#endif

// The finer blur's gradient at (x, y), the borders replicated.
static inline void blur_gradient(__global const ushort* b0, int W, int H, int x, int y, int* gx, int* gy) {
  *gx = (int)b0[y * W + clamp_index(x + 1, W)] - (int)b0[y * W + clamp_index(x - 1, W)];
  *gy = (int)b0[clamp_index(y + 1, H) * W + x] - (int)b0[clamp_index(y - 1, H) * W + x];
}

// Thin structures' flanks (stages/formulas.h, ref/edges.cpp): after
// classify, a crossing that it marked raisable (3), and whose first crossing
// along its gradient line either way is its other flank, takes the boosted
// level. Each work-item writes its own pixels only.
static inline void boost_pixel(__global const ushort* b0, __global const uchar* crossings, int W, int H, int high_sq,
                               int x, int y, __global uchar* level, __global uchar* mask) {
  int gx, gy;
  blur_gradient(b0, W, H, x, y, &gx, &gy);
  float nx, ny;
  line_direction(gx, gy, &nx, &ny);
  const int M = gx * gx + gy * gy;
  int flank = 0;
  for (int side = 1; side >= -1 && !flank; side -= 2) {
    int last_x = x, last_y = y;
    for (int d = 1; d <= THINOBS_LINE_REACH; ++d) {
      const int qx = x + line_offset(side * d, nx, gx, M), qy = y + line_offset(side * d, ny, gy, M);
      if (qx < 0 || qy < 0 || qx >= W || qy >= H) break;
      if (qx == last_x && qy == last_y) continue;
      last_x = qx;
      last_y = qy;
      if (!crossings[qy * W + qx]) continue;
      int qgx, qgy;
      blur_gradient(b0, W, H, qx, qy, &qgx, &qgy);
      flank = line_partners(gx, gy, qgx, qgy);
      break;
    }
  }
  if (!flank) return;
  const int strong = M * THINOBS_LINE_BOOST_SQ >= high_sq;
  level[y * W + x] = strong ? 2 : 1;
  if (strong) mask[y * W + x] = 255;
}

__kernel void boost_lines(__global const ushort* b0, __global const uchar* crossings, int W, int H, int high_sq,
                          __global uchar* level, __global uchar* mask) {
  const int x0 = get_global_id(0) * PIXELS_PER_ITEM, y = get_global_id(1);
  if (y >= H) return;
#if PIXELS_PER_ITEM > 1
  // A tenth of the pixels are raisable: their lanes, found in one test, not
  // a branch a pixel (which mispredicted on every other crossing).
  if (x0 + PIXELS_PER_ITEM <= W) {
    for (uint open = lane_bits(vloadV(0, crossings + y * W + x0) == (ucharV)(3)); open; open &= open - 1u)
      boost_pixel(b0, crossings, W, H, high_sq, x0 + 31 - (int)clz(open & (0u - open)), y, level, mask);
    return;
  }
#endif
  for (int x = x0; x < min(W, x0 + PIXELS_PER_ITEM); ++x)
    if (crossings[y * W + x] == 3) boost_pixel(b0, crossings, W, H, high_sq, x, y, level, mask);
}

// Hysteresis, one pass, as the device prefers it (HYSTERESIS_SERIAL, chosen
// on the host with the device type). Either way a pass floods tiles through
// the candidates from what is marked in and around them, and passes repeat
// until one adds none: the result is the set of candidates 8-connected to a
// strong one, whatever the order of work. A round of passes has a flag,
// status->grew, that the host reads: its first pass clears it (clear_flag;
// a kernel's store, not the host's write: tests/oclgrind/README.md) and its
// last sets it when it added a pixel (set_flag).
#if HYSTERESIS_SERIAL
// CPUs: one work-item a TILE_W x TILE_H tile floods it alone with a stack,
// from mask_in (every tile as the pass found it) into its own part of
// mask_out, the host swapping the two between passes: no work-item reads
// what another writes. The first pass floods each tile from its strong
// pixels; a later one redoes a tile only when a tile of its 3x3
// neighbourhood changed in the pass before (tile_dirty: 1 where one did),
// from the candidates on its border that now touch a mark outside it:
// inside, the tile was already closed. A tile it skips keeps in mask_out
// what it had two passes ago, the same since nothing reached it in between.
static inline void push_if_candidate(__global const uchar* level, __global uchar* mask, int W, int x, int y, int x0,
                                     int y0, ushort* stack, int* top) {
  if (mask[y * W + x] || !level[y * W + x]) return;
  mask[y * W + x] = 255;
  stack[(*top)++] = (ushort)((y - y0) * TILE_W + (x - x0));
}

__kernel void hysteresis_pass(__global const uchar* level, __global const uchar* mask_in, int W, int H,
                              __global uchar* mask_out, __global EdgeStatus* status, int clear_flag, int set_flag,
                              int first_pass, __global const int* dirty_in, __global int* dirty_out) {
  const int tiles_x = (W + TILE_W - 1) / TILE_W, tiles_y = (H + TILE_H - 1) / TILE_H;
  const int t = get_global_id(0);
  if (clear_flag && t == 0) status->grew = 0;
  if (t >= tiles_x * tiles_y) return;
  const int tx = t % tiles_x, ty = t / tiles_x;
  const int x0 = tx * TILE_W, y0 = ty * TILE_H, x1 = min(W, x0 + TILE_W), y1 = min(H, y0 + TILE_H);
  int dirty = first_pass;
  for (int j = max(0, ty - 1); j <= min(tiles_y - 1, ty + 1) && !first_pass; ++j)
    for (int i = max(0, tx - 1); i <= min(tiles_x - 1, tx + 1); ++i) dirty |= dirty_in[j * tiles_x + i];
  if (!dirty) {
    dirty_out[t] = 0;
    return;
  }
  ushort stack[TILE_W * TILE_H];
  int top = 0, added = 0;
  for (int y = y0; y < y1; ++y) {
    int x = x0;
    for (; x + 16 <= x1; x += 16) {  // most of a tile has no strong pixel: 16 bytes a test
      const int i = y * W + x;
      const uchar16 m = vload16(0, mask_in + i);
      if (i % 16 == 0) *(__global uchar16*)(mask_out + i) = m;  // one store (PoCL's vstore16 makes 16)
      else vstore16(m, 0, mask_out + i);
      if (!first_pass || !any(m != (uchar16)(0))) continue;
      for (int u = x; u < x + 16; ++u)
        if (mask_in[y * W + u]) stack[top++] = (ushort)((y - y0) * TILE_W + (u - x0));
    }
    for (; x < x1; ++x) {
      mask_out[y * W + x] = mask_in[y * W + x];
      if (first_pass && mask_in[y * W + x]) stack[top++] = (ushort)((y - y0) * TILE_W + (x - x0));
    }
  }
  // The border: candidates touching a mark outside the tile.
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; x += (y == y0 || y == y1 - 1) ? 1 : max(1, x1 - 1 - x0)) {
      if (mask_in[y * W + x] || !level[y * W + x]) continue;
      int near = 0;
      for (int v = max(0, y - 1); v <= min(H - 1, y + 1); ++v)
        for (int u = max(0, x - 1); u <= min(W - 1, x + 1); ++u)
          near |= (u < x0 || u >= x1 || v < y0 || v >= y1) && mask_in[v * W + u];
      if (!near) continue;
      const int before = top;
      push_if_candidate(level, mask_out, W, x, y, x0, y0, stack, &top);
      added += top - before;
    }
  // Flood through the tile's candidates.
  while (top > 0) {
    const int k = stack[--top], px = x0 + k % TILE_W, py = y0 + k / TILE_W;
    for (int v = max(y0, py - 1); v <= min(y1 - 1, py + 1); ++v)
      for (int u = max(x0, px - 1); u <= min(x1 - 1, px + 1); ++u) {
        const int before = top;
        push_if_candidate(level, mask_out, W, u, v, x0, y0, stack, &top);
        added += top - before;
      }
  }
  dirty_out[t] = added > 0;
  if (added && set_flag) atomic_or((volatile __global int*)&status->grew, 1);
}
#else
// GPUs: a work-group a tile, a work-item a pixel, rounds in local memory
// until the tile is stable; from mask_in (the tile and its border as the pass
// found them) to mask_out, the host swapping the two between passes.
__kernel __attribute__((reqd_work_group_size(TILE_W, TILE_H, 1)))
void hysteresis_pass(__global const uchar* level, __global const uchar* mask_in, int W, int H,
                     __global uchar* mask_out, __global EdgeStatus* status, int clear_flag, int set_flag) {
  __local uchar tile[TILE_H + 2][TILE_W + 2];
  __local int grew;
  const int lx = get_local_id(0), ly = get_local_id(1);
  if (clear_flag && get_global_id(0) == 0 && get_global_id(1) == 0) status->grew = 0;
  const int x0 = get_group_id(0) * TILE_W - 1, y0 = get_group_id(1) * TILE_H - 1;
  for (int k = ly * TILE_W + lx; k < (TILE_W + 2) * (TILE_H + 2); k += TILE_W * TILE_H) {
    const int tx = k % (TILE_W + 2), ty = k / (TILE_W + 2), gx = x0 + tx, gy = y0 + ty;
    tile[ty][tx] = gx >= 0 && gy >= 0 && gx < W && gy < H ? mask_in[gy * W + gx] : 0;
  }
  if (lx == 0 && ly == 0) grew = 0;
  const int x = x0 + 1 + lx, y = y0 + 1 + ly;
  const int inside = x < W && y < H;
  const int candidate = inside && level[y * W + x] != 0;
  barrier(CLK_LOCAL_MEM_FENCE);
  const uchar start = tile[ly + 1][lx + 1];
  uchar mine = start;
  for (;;) {
    int grow = 0;
    if (candidate && !mine)
      for (int dy = 0; dy <= 2; ++dy)
        for (int dx = 0; dx <= 2; ++dx) grow |= tile[ly + dy][lx + dx] != 0;
    barrier(CLK_LOCAL_MEM_FENCE);  // every read of this round before any write
    if (grow) {
      tile[ly + 1][lx + 1] = 255;
      mine = 255;
      atomic_or(&grew, 1);
    }
    barrier(CLK_LOCAL_MEM_FENCE);
    const int again = grew;
    barrier(CLK_LOCAL_MEM_FENCE);  // every read of the flag before it is cleared
    if (lx == 0 && ly == 0) grew = 0;
    if (!again) break;
  }
  if (inside) {
    mask_out[y * W + x] = mine;
    if (mine != start && set_flag) atomic_or((volatile __global int*)&status->grew, 1);
  }
}
#endif

#if PIXELS_PER_ITEM > 1
// The sum of a vector's lanes (once a row: the compiler picks how).
static inline int lane_sum(intV v) {
  int lanes[PIXELS_PER_ITEM];
  vstoreV(v, 0, lanes);
  int sum = 0;
  for (int k = 0; k < PIXELS_PER_ITEM; ++k) sum += lanes[k];
  return sum;
}
#endif

// Edges per row (and the strong among them), one work-item a row.
__kernel void count_row_edges(__global const uchar* mask, __global const uchar* level, int W, int H,
                              __global int* row_edges, __global int* row_strong) {
  const int y = get_global_id(0);
  if (y >= H) return;
  int n = 0, strong = 0, x = 0;
#if PIXELS_PER_ITEM > 1
  intV on_v = (intV)(0), strong_v = (intV)(0);  // lanes count -1 a hit
  for (; x + PIXELS_PER_ITEM <= W; x += PIXELS_PER_ITEM) {
    const intV on = convert_intV(vloadV(0, mask + y * W + x)) != 0;
    on_v += on;
    strong_v += on & (convert_intV(vloadV(0, level + y * W + x)) == 2);
  }
  n = -lane_sum(on_v), strong = -lane_sum(strong_v);
#endif
  for (; x < W; ++x) {
    const int on = mask[y * W + x] != 0;
    n += on;
    strong += on && level[y * W + x] == 2;
  }
  row_edges[y] = n;
  row_strong[y] = strong;
}

// Edges in the rows above row y (a sum of a few hundred counts): where its
// edges start in the raster-order list.
static inline int edges_before_row(__global const int* row_edges, int y) {
  int n = 0;
  for (int j = 0; j < y; ++j) n += row_edges[j];
  return n;
}

// One edge of the list at (x, y), number n: the subpixel crossing
// (stages/formulas.h) and the finer blur's gradient in grey levels / px,
// times per_level (1 / EdgePlan::kGradientScale, a power of two): exact,
// where a device's division need not be.
static inline ALWAYS_INLINE void list_edge(__global const ushort* b0, __global const ushort* b1, int W, int row,
                                           int up, int down, int x, int y, float per_level, int n,
                                           __global int* index, __global EdgePixel* edges) {
  const int left = row + clamp_index(x - 1, W), right = row + clamp_index(x + 1, W);
  EdgePixel e;
  e.x = x;
  e.y = y;
  float dx, dy;
  subpixel_offset(dog_at(b0, b1, row + x), dog_at(b0, b1, left), dog_at(b0, b1, right), dog_at(b0, b1, up + x),
                  dog_at(b0, b1, down + x), &dx, &dy);
  e.sx = (float)x + dx;
  e.sy = (float)y + dy;
  e.gx = (float)((int)b0[right] - (int)b0[left]) * per_level;
  e.gy = (float)((int)b0[down + x] - (int)b0[up + x]) * per_level;
  e.magnitude = THINOBS_SQRT(e.gx * e.gx + e.gy * e.gy);
  index[row + x] = n;
  edges[n] = e;
}

// A row of the map as one bit a pixel (rows of (W + 31) / 32 words) and,
// before each word, the edges before it in raster order (n: before the
// row): what the search tests (search.cl's Target).
static inline void row_bits(__global const uchar* mask, int W, int y, int n, __global uint* bits,
                            __global int* before) {
  const int words = (W + 31) / 32;
  for (int w = 0; w < words; ++w) {
    const int x0 = w * 32;
    uint b = 0;
    if (x0 + 32 <= W) {
      b = bits_of_16(vload16(0, mask + y * W + x0) != (uchar16)(0)) |
          bits_of_16(vload16(0, mask + y * W + x0 + 16) != (uchar16)(0)) << 16;
    } else {
      for (int x = x0; x < W; ++x) b |= (uint)(mask[y * W + x] != 0) << (x - x0);
    }
    bits[y * words + w] = b;
    before[y * words + w] = n;
    n += (int)popcount(b);
  }
}

// The edge list, the index map and the bits, one work-item a row.
// The last row writes the totals into status.
__kernel void list_edges(__global const uchar* mask, __global const ushort* b0, __global const ushort* b1, int W,
                         int H, __global const int* row_edges, __global const int* row_strong, float per_level,
                         __global int* index, __global EdgePixel* edges, __global uint* bits, __global int* before,
                         __global EdgeStatus* status) {
  const int y = get_global_id(0);
  if (y >= H) return;
  int n = edges_before_row(row_edges, y);
  row_bits(mask, W, y, n, bits, before);
  if (y == H - 1) {
    int strong = 0;
    for (int j = 0; j < H; ++j) strong += row_strong[j];
    status->edges = n + row_edges[y];
    status->strong = strong;
  }
  const int up = clamp_index(y - 1, H) * W, down = clamp_index(y + 1, H) * W, row = y * W;
  int x = 0;
#if PIXELS_PER_ITEM > 1
  // A vector of the row at a time: its edges taken by their bits, lowest
  // first, without a branch a pixel (edges lie at random along a row).
  for (; x + PIXELS_PER_ITEM <= W; x += PIXELS_PER_ITEM) {
    STORE_V(intV, (intV)(-1), index, row + x);
    const charV on = vloadV(0, mask + row + x) != (ucharV)(0);
    if (!any(on)) continue;
    uint bits = lane_bits(on);
    while (bits) {
      const int k = 31 - (int)clz(bits & (0u - bits));
      bits &= bits - 1;
      list_edge(b0, b1, W, row, up, down, x + k, y, per_level, n, index, edges);
      ++n;
    }
  }
#endif
  for (; x < W; ++x) {
    if (!mask[row + x]) {
      index[row + x] = -1;
      continue;
    }
    list_edge(b0, b1, W, row, up, down, x, y, per_level, n, index, edges);
    ++n;
  }
}
