// Stage 2, distance (ref/distance.cpp is the meaning): the Euclidean distance
// transform up to a reach R, with the nearest edge, in integers.
#define FAR_SQUARED (1 << 29)  // ref::kFarSquared: no edge within R in this column

// Phase 1, one work-item a column (PIXELS_PER_ITEM adjacent columns, on
// lanes): the nearest edge in the column (the upper one on a tie), its
// squared distance (FAR_SQUARED beyond R) and its index in the edge list, so
// that phase 2 picks it up with the distance and needs no lookup of its own.
// col_row is the downward sweep's scratch.
static inline void nearest_in_column(__global const uchar* mask, __global const int* index, int W, int H, int R2,
                                     int x, __global int* col_sq, __global int* col_row, __global int* col_edge) {
  int above = -1;
  for (int y = 0; y < H; ++y) {
    if (mask[y * W + x]) above = y;
    col_row[y * W + x] = above;
  }
  int below = -1;
  for (int y = H - 1; y >= 0; --y) {
    if (mask[y * W + x]) below = y;
    int row = col_row[y * W + x];
    if (below >= 0 && (row < 0 || below - y < y - row)) row = below;
    col_sq[y * W + x] = row < 0 || (y - row) * (y - row) > R2 ? FAR_SQUARED : (y - row) * (y - row);
    col_edge[y * W + x] = row < 0 ? -1 : index[row * W + x];
  }
}

__kernel void distance_columns(__global const uchar* mask, __global const int* index, int W, int H, int R2,
                               __global int* col_sq, __global int* col_row, __global int* col_edge) {
  const int x0 = get_global_id(0) * PIXELS_PER_ITEM;
  if (x0 >= W) return;
#if PIXELS_PER_ITEM > 1
  if (x0 + PIXELS_PER_ITEM <= W) {
    // The edges' indices ride along with their rows (col_edge: the downward sweep's, then the nearer).
    intV above = (intV)(-1), above_edge = (intV)(-1);
    for (int y = 0; y < H; ++y) {
      const intV on = convert_intV(vloadV(0, mask + y * W + x0)) != 0;
      above = select(above, (intV)(y), on);
      above_edge = select(above_edge, vloadV(0, index + y * W + x0), on);
      STORE_V(intV, above, col_row, y * W + x0);
      STORE_V(intV, above_edge, col_edge, y * W + x0);
    }
    intV below = (intV)(-1), below_edge = (intV)(-1);
    for (int y = H - 1; y >= 0; --y) {
      const intV on = convert_intV(vloadV(0, mask + y * W + x0)) != 0;
      below = select(below, (intV)(y), on);
      below_edge = select(below_edge, vloadV(0, index + y * W + x0), on);
      intV row = vloadV(0, col_row + y * W + x0);
      const intV take = (below >= 0) & ((row < 0) | (below - (intV)(y) < (intV)(y) - row));
      row = select(row, below, take);
      STORE_V(intV, select(vloadV(0, col_edge + y * W + x0), below_edge, take), col_edge, y * W + x0);
      const intV d = (intV)(y) - row;
      STORE_V(intV, select(d * d, (intV)(FAR_SQUARED), (row < 0) | (d * d > R2)), col_sq, y * W + x0);
    }
    return;
  }
#endif
  for (int x = x0; x < min(W, x0 + PIXELS_PER_ITEM); ++x)
    nearest_in_column(mask, index, W, H, R2, x, col_sq, col_row, col_edge);
}

// Phase 2, one work-item a pixel (PIXELS_PER_ITEM of a row): the least
// (x - i)^2 + G(i) over the columns within R (the leftmost on a tie); INT_MAX
// and -1 beyond R.
static inline void nearest_in_window(__global const int* col_sq, __global const int* col_edge, int W, int R, int x,
                                     int y, __global int* squared, __global int* nearest) {
  int best = FAR_SQUARED, arg = -1;
  const int lo = max(0, x - R), hi = min(W - 1, x + R);
  for (int i = lo; i <= hi; ++i) {
    const int v = (x - i) * (x - i) + col_sq[y * W + i];
    if (v < best) {
      best = v;
      arg = i;
    }
  }
  const int none = best > R * R;
  squared[y * W + x] = none ? INT_MAX : best;
  nearest[y * W + x] = none ? -1 : col_edge[y * W + arg];
}

#if PIXELS_PER_ITEM > 1
// PIXELS_PER_ITEM values of a row from x on, `fill` where they are outside it.
static inline intV row_vector_or(__global const int* row, int x, int W, int fill) {
  if (x >= 0 && x + PIXELS_PER_ITEM <= W) return vloadV(0, row + x);
  int v[PIXELS_PER_ITEM];
  for (int j = 0; j < PIXELS_PER_ITEM; ++j) v[j] = x + j >= 0 && x + j < W ? row[x + j] : fill;
  return vloadV(0, v);
}
#endif

__kernel void distance_rows(__global const int* col_sq, __global const int* col_edge, int W, int H, int R,
                            __global int* squared, __global int* nearest) {
  const int x0 = get_global_id(0) * PIXELS_PER_ITEM, y = get_global_id(1);
  if (x0 >= W || y >= H) return;
#if PIXELS_PER_ITEM > 1
  if (x0 + PIXELS_PER_ITEM <= W) {
    // The same columns in the same order for every lane: i = x - R ... x + R;
    // a column outside the image is as far as one without an edge.
    intV best = (intV)(FAR_SQUARED), edge = (intV)(-1);
    for (int o = -R; o <= R; ++o) {
      const intV v = (intV)(o * o) + row_vector_or(col_sq + y * W, x0 + o, W, FAR_SQUARED);
      const intV better = v < best;
      best = select(best, v, better);
      edge = select(edge, row_vector_or(col_edge + y * W, x0 + o, W, -1), better);
    }
    const intV none = best > (intV)(R * R);
    STORE_V(intV, select(best, (intV)(INT_MAX), none), squared, y * W + x0);
    STORE_V(intV, select(edge, (intV)(-1), none), nearest, y * W + x0);
    return;
  }
#endif
  for (int x = x0; x < min(W, x0 + PIXELS_PER_ITEM); ++x) nearest_in_window(col_sq, col_edge, W, R, x, y, squared, nearest);
}
