// Stage 2, distance (ref/distance.cpp is the meaning): the Euclidean distance
// transform up to a reach R, with the nearest edge, in integers.
#define FAR_SQUARED (1 << 29)  // ref::kFarSquared: no edge within R in this column

// Phase 1, one work-item a column (PIXELS_PER_ITEM adjacent columns, on
// lanes): the nearest edge in the column (the upper one on a tie), its row and
// squared distance, FAR_SQUARED beyond R.
static inline void nearest_in_column(__global const uchar* mask, int W, int H, int R2, int x, __global int* col_sq,
                                     __global int* col_row) {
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
    col_row[y * W + x] = row;
    col_sq[y * W + x] = row < 0 || (y - row) * (y - row) > R2 ? FAR_SQUARED : (y - row) * (y - row);
  }
}

__kernel void distance_columns(__global const uchar* mask, int W, int H, int R2, __global int* col_sq,
                               __global int* col_row) {
  const int x0 = get_global_id(0) * PIXELS_PER_ITEM;
  if (x0 >= W) return;
#if PIXELS_PER_ITEM > 1
  if (x0 + PIXELS_PER_ITEM <= W) {
    intV above = (intV)(-1);
    for (int y = 0; y < H; ++y) {
      above = select(above, (intV)(y), convert_intV(vloadV(0, mask + y * W + x0)) != 0);
      STORE_V(intV, above, col_row, y * W + x0);
    }
    intV below = (intV)(-1);
    for (int y = H - 1; y >= 0; --y) {
      below = select(below, (intV)(y), convert_intV(vloadV(0, mask + y * W + x0)) != 0);
      intV row = vloadV(0, col_row + y * W + x0);
      row = select(row, below, (below >= 0) & ((row < 0) | (below - (intV)(y) < (intV)(y) - row)));
      STORE_V(intV, row, col_row, y * W + x0);
      const intV d = (intV)(y) - row;
      STORE_V(intV, select(d * d, (intV)(FAR_SQUARED), (row < 0) | (d * d > R2)), col_sq, y * W + x0);
    }
    return;
  }
#endif
  for (int x = x0; x < min(W, x0 + PIXELS_PER_ITEM); ++x) nearest_in_column(mask, W, H, R2, x, col_sq, col_row);
}

// Phase 2, one work-item a pixel (PIXELS_PER_ITEM of a row): the least
// (x - i)^2 + G(i) over the columns within R (the leftmost on a tie); INT_MAX
// and -1 beyond R.
static inline void nearest_in_window(__global const int* col_sq, __global const int* col_row,
                                     __global const int* index, int W, int R, int x, int y, __global int* squared,
                                     __global int* nearest) {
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
  nearest[y * W + x] = none ? -1 : index[col_row[y * W + arg] * W + arg];
}

__kernel void distance_rows(__global const int* col_sq, __global const int* col_row, __global const int* index, int W,
                            int H, int R, __global int* squared, __global int* nearest) {
  const int x0 = get_global_id(0) * PIXELS_PER_ITEM, y = get_global_id(1);
  if (x0 >= W || y >= H) return;
#if PIXELS_PER_ITEM > 1
  if (x0 >= R && x0 + PIXELS_PER_ITEM + R <= W) {
    // The same columns in the same order for every lane: i = x - R ... x + R.
    intV best = (intV)(FAR_SQUARED), arg = (intV)(-1);
    const intV lane = vloadV(0, kLane);
    for (int o = -R; o <= R; ++o) {
      const intV v = (intV)(o * o) + vloadV(0, col_sq + y * W + x0 + o);
      const intV better = v < best;
      best = select(best, v, better);
      arg = select(arg, lane + (intV)(x0 + o), better);
    }
    int b[PIXELS_PER_ITEM], a[PIXELS_PER_ITEM];
    vstoreV(best, 0, b);
    vstoreV(arg, 0, a);
    for (int j = 0; j < PIXELS_PER_ITEM; ++j) {
      const int none = b[j] > R * R;
      squared[y * W + x0 + j] = none ? INT_MAX : b[j];
      nearest[y * W + x0 + j] = none ? -1 : index[col_row[y * W + a[j]] * W + a[j]];
    }
    return;
  }
#endif
  for (int x = x0; x < min(W, x0 + PIXELS_PER_ITEM); ++x) nearest_in_window(col_sq, col_row, index, W, R, x, y, squared, nearest);
}
