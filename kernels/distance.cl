// Stage 2, distance (ref/distance.cpp is the meaning): the Euclidean distance
// transform up to a reach R, with the nearest edge, in integers.

// Phase 1, one work-item a column (PIXELS_PER_ITEM adjacent columns, on
// lanes): the nearest edge in the column (the upper one on a tie), its
// squared distance (THINOBS_FAR_SQUARED beyond R) and its index in the edge list, so
// that phase 2 picks it up with the distance and needs no lookup of its own.
// col_row is the downward sweep's scratch. col_sq and col_edge have rows of
// `pitch` values: PIXELS_PER_ITEM of padding (no edge) left of the image's
// columns and at least as many right of them, so that phase 2's vectors
// load any window they reach without a clamp (COLUMN(x, y) is where column x
// of row y is).
#define COLUMN(x, y) ((y) * pitch + PIXELS_PER_ITEM + (x))
static inline void nearest_in_column(__global const uchar* mask, __global const int* index, int W, int H, int R2,
                                     int x, int pitch, __global int* col_sq, __global int* col_row,
                                     __global int* col_edge) {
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
    col_sq[COLUMN(x, y)] = row < 0 || (y - row) * (y - row) > R2 ? THINOBS_FAR_SQUARED : (y - row) * (y - row);
    col_edge[COLUMN(x, y)] = row < 0 ? -1 : index[row * W + x];
  }
}

static inline void no_edge_in_columns(int from, int to, int H, int pitch, __global int* col_sq,
                                      __global int* col_edge) {
  for (int y = 0; y < H; ++y)
    for (int x = from; x < to; ++x) {
      col_sq[COLUMN(x, y)] = THINOBS_FAR_SQUARED;
      col_edge[COLUMN(x, y)] = -1;
    }
}

__kernel void distance_columns(__global const uchar* mask, __global const int* index, int W, int H, int R2, int pitch,
                               __global int* col_sq, __global int* col_row, __global int* col_edge) {
  const int x0 = get_global_id(0) * PIXELS_PER_ITEM;
  if (x0 >= W) return;
  // The first work-item writes the left padding, the last the right.
  if (x0 == 0) no_edge_in_columns(-PIXELS_PER_ITEM, 0, H, pitch, col_sq, col_edge);
  if (x0 + PIXELS_PER_ITEM >= W) no_edge_in_columns(W, pitch - PIXELS_PER_ITEM, H, pitch, col_sq, col_edge);
#if PIXELS_PER_ITEM > 1
  if (x0 + PIXELS_PER_ITEM <= W) {
    // The edges' indices ride along with their rows (col_edge: the downward sweep's, then the nearer).
    intV above = (intV)(-1), above_edge = (intV)(-1);
    for (int y = 0; y < H; ++y) {
      const intV on = convert_intV(vloadV(0, mask + y * W + x0)) != 0;
      above = select(above, (intV)(y), on);
      above_edge = select(above_edge, vloadV(0, index + y * W + x0), on);
      STORE_V(intV, above, col_row, y * W + x0);
      STORE_V(intV, above_edge, col_edge, COLUMN(x0, y));
    }
    intV below = (intV)(-1), below_edge = (intV)(-1);
    for (int y = H - 1; y >= 0; --y) {
      const intV on = convert_intV(vloadV(0, mask + y * W + x0)) != 0;
      below = select(below, (intV)(y), on);
      below_edge = select(below_edge, vloadV(0, index + y * W + x0), on);
      intV row = vloadV(0, col_row + y * W + x0);
      const intV take = (below >= 0) & ((row < 0) | (below - (intV)(y) < (intV)(y) - row));
      row = select(row, below, take);
      STORE_V(intV, select(vloadV(0, col_edge + COLUMN(x0, y)), below_edge, take), col_edge, COLUMN(x0, y));
      const intV d = (intV)(y) - row;
      STORE_V(intV, select(d * d, (intV)(THINOBS_FAR_SQUARED), (row < 0) | (d * d > R2)), col_sq, COLUMN(x0, y));
    }
    return;
  }
#endif
  for (int x = x0; x < min(W, x0 + PIXELS_PER_ITEM); ++x)
    nearest_in_column(mask, index, W, H, R2, x, pitch, col_sq, col_row, col_edge);
}

// Phase 2, one work-item a pixel (PIXELS_PER_ITEM of a row): the least
// (x - i)^2 + G(i) over the columns within R (the leftmost on a tie); INT_MAX
// and -1 beyond R.
static inline void nearest_in_window(__global const int* col_sq, __global const int* col_edge, int W, int R,
                                     int pitch, int x, int y, __global int* squared, __global int* nearest) {
  int best = THINOBS_FAR_SQUARED, arg = -1;
  const int lo = max(0, x - R), hi = min(W - 1, x + R);
  for (int i = lo; i <= hi; ++i) {
    const int v = (x - i) * (x - i) + col_sq[COLUMN(i, y)];
    if (v < best) {
      best = v;
      arg = i;
    }
  }
  const int none = best > R * R;
  squared[y * W + x] = none ? INT_MAX : best;
  nearest[y * W + x] = none ? -1 : col_edge[COLUMN(arg, y)];
}

__kernel void distance_rows(__global const int* col_sq, __global const int* col_edge, int W, int H, int R, int pitch,
                            __global int* squared, __global int* nearest) {
  const int x0 = get_global_id(0) * PIXELS_PER_ITEM, y = get_global_id(1);
  if (x0 >= W || y >= H) return;
#if PIXELS_PER_ITEM > 1
  if (x0 + PIXELS_PER_ITEM <= W) {
    // The same columns in the same order for every lane: i = x - R ... x + R;
    // a column outside the image is as far as one without an edge (the
    // padding's), and offsets where every lane's is outside are left out.
    intV best = (intV)(THINOBS_FAR_SQUARED), edge = (intV)(-1);
    for (int o = max(-R, 1 - PIXELS_PER_ITEM - x0); o <= min(R, W - 1 - x0); ++o) {
      const intV v = (intV)(o * o) + vloadV(0, col_sq + COLUMN(x0 + o, y));
      const intV better = v < best;
      best = select(best, v, better);
      edge = select(edge, vloadV(0, col_edge + COLUMN(x0 + o, y)), better);
    }
    const intV none = best > (intV)(R * R);
    STORE_V(intV, select(best, (intV)(INT_MAX), none), squared, y * W + x0);
    STORE_V(intV, select(edge, (intV)(-1), none), nearest, y * W + x0);
    return;
  }
#endif
  for (int x = x0; x < min(W, x0 + PIXELS_PER_ITEM); ++x)
    nearest_in_window(col_sq, col_edge, W, R, pitch, x, y, squared, nearest);
}
