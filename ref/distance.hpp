#pragma once
// Reference stage 2, distance: exact Euclidean distance transform of an edge
// map with the index of the nearest edge (Meijster, Roerdink and Hesselink
// 2000, in integers: every backend that follows the same steps gets the same
// distances and, on ties, the same nearest edge).
#include "host/stages.hpp"

namespace thinobs::ref {

void distance(const EdgeMap& edges, DistanceField& out);

// "No edge in this column": large, yet sums stay in 32 bits.
constexpr int kFarSquared = 1 << 29;

// Phase 2 for one row, shared with simd/ (it is serial along the row): for
// each x in [0, W), the column i minimising (x - i)^2 + G[i] (ties broken the
// same way for every caller) and that minimum. s, t: scratch of W ints each.
void lower_envelope(const int* G, int W, int* s, int* t, int* argmin, int* minimum);

}  // namespace thinobs::ref
