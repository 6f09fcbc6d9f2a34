#include "caging/roadmaps/roadmap_size.h"

#include <cmath>

namespace caging {

RoadmapSize estimate_squeeze_roadmap(int cells, int facets, int dimension, int fingers,
                                     const std::vector<std::vector<int>>& symmetries) {
  std::vector<std::vector<int>> group = symmetries;
  if (group.empty()) {
    group.emplace_back(fingers);
    for (int i = 0; i < fingers; ++i) group.back()[i] = i;
  }
  // Burnside: orbits = mean over the group of the tuples each permutation
  // fixes. A permutation with k cycles fixes C^k cell tuples; a tuple with
  // exactly one facet entry is fixed only if that finger is a fixed point
  // (a longer cycle would repeat the facet): fixed_points * F * C^(k-1).
  const double c = cells;
  double tuples = 0.0, with_facet = 0.0;
  for (const auto& p : group) {
    std::vector<char> seen(p.size(), 0);
    int cycles = 0, fixed = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (seen[i]) continue;
      ++cycles;
      if (p[i] == static_cast<int>(i)) ++fixed;
      for (std::size_t j = i; !seen[j]; j = static_cast<std::size_t>(p[j])) seen[j] = 1;
    }
    tuples += std::pow(c, cycles);
    with_facet += fixed * static_cast<double>(facets) * std::pow(c, cycles - 1);
  }
  RoadmapSize out;
  out.configuration_cells = tuples / static_cast<double>(group.size());
  out.intersections = with_facet / static_cast<double>(group.size());
  out.subproblems = out.configuration_cells + out.intersections;
  // Bytes per entry of the roadmap's containers (libstdc++, 64-bit): a key is
  // a vector of n ints (24 bytes + a 16-byte-aligned heap block); a cell is
  // held in the seen set, the key list and the index (hash nodes ~32 bytes)
  // plus its graph vertex; an intersection in its work list (three keys and
  // a result with n minimizer points), the scheduled set and the weight map,
  // plus its graph edge.
  const double key = 24.0 + 16.0 * std::ceil((4.0 * fingers + 8.0) / 16.0);
  const double point = 32.0 + 8.0 * dimension;
  const double per_cell = 3.0 * key + 2.0 * 32.0 + 16.0;
  const double per_intersection = 5.0 * key + 3.0 * 32.0 + 48.0 + fingers * point + 16.0;
  out.bytes = out.configuration_cells * per_cell + out.intersections * per_intersection;
  return out;
}

RoadmapSize estimate_two_finger_roadmaps(long cells, long facets, long points, long edges, bool squeeze, bool stretch) {
  // Bytes per roadmap vertex: its value and flags (10), the bottleneck
  // search's critical value, set, heap and union-find entries (~60), the cage
  // states' plateau, descent list and labels (~44), the report's pair decoding
  // and ordered union-find (~16); per edge: the edge (16) and its two
  // adjacency arcs (32).
  constexpr double kPerVertex = 130.0, kPerEdge = 48.0;
  RoadmapSize out;
  auto add = [&](double vertices, double arcs) {
    out.configuration_cells += vertices;
    out.intersections += arcs;
    out.bytes += vertices * kPerVertex + arcs * kPerEdge;
  };
  if (squeeze) add(0.5 * static_cast<double>(cells) * (static_cast<double>(cells) + 1.0), static_cast<double>(facets) * cells);
  if (stretch) add(0.5 * static_cast<double>(points) * (static_cast<double>(points) + 1.0), static_cast<double>(edges) * points);
  out.subproblems = out.configuration_cells + out.intersections;
  return out;
}

}  // namespace caging
