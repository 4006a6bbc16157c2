#pragma once
// Reference stage 2, distance: the Euclidean distance transform of an edge
// map up to DistanceParams::max_px, with the index of the nearest edge, in
// integers and with one tie rule, so that every backend that follows the
// same steps gets the same distances and the same nearest edge.
#include "stages/candidates.hpp"

namespace thinobs::ref {

void distance(const EdgeMap& edges, const DistanceParams& params, DistanceField& out);

}  // namespace thinobs::ref
