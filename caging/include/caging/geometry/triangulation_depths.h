#pragma once
// Faces of a 2D constrained triangulation by nesting depth: how many
// constraints a walk from the infinite face must cross to reach them (odd:
// inside the constrained rings, for rings that do not cross).
#include <queue>
#include <vector>

namespace caging {

/// Sets f->info().depth of every face of `cdt` (an int, -1 before), flooding
/// each depth across unconstrained edges; the faces past its constraints
/// seed the next depth. CGAL 5.5 has no mark_domain_in_triangulation.
template <typename Cdt>
void mark_triangulation_depths(Cdt& cdt) {
  std::vector<typename Cdt::Face_handle> border{cdt.infinite_face()};
  for (int depth = 0; !border.empty(); ++depth) {
    std::vector<typename Cdt::Face_handle> next;
    for (const auto& start : border) {
      if (start->info().depth >= 0) continue;
      start->info().depth = depth;
      std::queue<typename Cdt::Face_handle> queue;
      queue.push(start);
      while (!queue.empty()) {
        const auto f = queue.front();
        queue.pop();
        for (int i = 0; i < 3; ++i) {
          const auto g = f->neighbor(i);
          if (g->info().depth >= 0) continue;
          if (cdt.is_constrained({f, i})) {
            next.push_back(g);
          } else {
            g->info().depth = depth;
            queue.push(g);
          }
        }
      }
    }
    border = std::move(next);
  }
}

}  // namespace caging
