#pragma once
// Reference stage 2, distance: exact Euclidean distance transform of an edge
// map with the index of the nearest edge (Meijster, Roerdink and Hesselink
// 2000, in integers: every backend that follows the same steps gets the same
// distances and, on ties, the same nearest edge).
#include "host/stages.hpp"

namespace thinobs::ref {

void distance(const EdgeMap& edges, DistanceField& out);

}  // namespace thinobs::ref
