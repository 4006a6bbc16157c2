// Stage 3, search (ref/search.cpp is the meaning): one work-item a request
// walks its segment at unit steps, each pixel once, and summarises the edges
// on it that pass the candidate check (host/stage_formulas.h).
__kernel void search_segments(__global const int* index, __global const EdgePixel* edges, int W, int H,
                              __global const SearchRequest* requests, int n_requests, float ratio2, float cos_max2,
                              __global SearchResult* results) {
  const int i = get_global_id(0);
  if (i >= n_requests) return;
  const SearchRequest r = requests[i];
  float n = 0.0f, mean = 0.0f, m2 = 0.0f;
  if (r.t_max >= r.t_min) {
    const int steps = (int)floor(r.t_max - r.t_min);
    int last_x = -1, last_y = -1;
    for (int k = 0; k <= steps; ++k) {
      const float t = r.t_min + (float)k;
      const int x = (int)floor(r.origin_x + t * r.dir_x + 0.5f);
      const int y = (int)floor(r.origin_y + t * r.dir_y + 0.5f);
      if (x < 0 || y < 0 || x >= W || y >= H) continue;
      if (x == last_x && y == last_y) continue;
      last_x = x;
      last_y = y;
      const int e = index[y * W + x];
      if (e < 0) continue;
      const EdgePixel c = edges[e];
      if (gradients_match(r.gx, r.gy, c.gx, c.gy, ratio2, cos_max2))
        summary_add(&n, &mean, &m2, position_on_line(r.origin_x, r.origin_y, r.dir_x, r.dir_y, c.sx, c.sy, c.gx, c.gy));
    }
  }
  SearchResult out;
  out.count = (int)n;
  out.mean_t = out.count > 0 ? mean : 0.0f;
  out.variance = out.count > 0 ? m2 / n : 0.0f;
  results[i] = out;
}
