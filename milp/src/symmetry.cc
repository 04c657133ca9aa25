#include "symmetry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace formbench::milp::detail {

namespace {

double coord(Vec2 p, int c) { return c == 0 ? p.x : p.y; }

}  // namespace

std::vector<OrderRow> symmetry_orders(const Model& m, const std::vector<Vec2>* root) {
  // Sides: 0 left, 1 right (order Y), 2 below, 3 above (order X).
  auto on_side = [&](int i, int side) {
    const Vec2 p = m.start[i];
    switch (side) {
      case 0:
        return p.x <= m.bbox.min.x;
      case 1:
        return p.x >= m.bbox.max.x;
      case 2:
        return p.y <= m.bbox.min.y;
      default:
        return p.y >= m.bbox.max.y;
    }
  };
  std::array<int, 4> count{};
  for (int i = 0; i < m.n; ++i)
    for (int side = 0; side < 4; ++side) count[side] += on_side(i, side) ? 1 : 0;
  // The side of each robot: its only one, or for a corner robot the side with more robots whose
  // root target conflicts with its own (closer than the spacing), ties the larger side.
  std::vector<int> side_of(m.n, -1);
  for (int i = 0; i < m.n; ++i) {
    int best = -1;
    long best_score = -1;
    for (int side = 0; side < 4; ++side) {
      if (!on_side(i, side)) continue;
      long near = 0;
      if (root)
        for (int j = 0; j < m.n; ++j)
          if (j != i && on_side(j, side) &&
              std::max(std::fabs((*root)[i].x - (*root)[j].x),
                       std::fabs((*root)[i].y - (*root)[j].y)) < m.spacing)
            ++near;
      const long score = near * (m.n + 1) + count[side];
      if (score > best_score) {
        best_score = score;
        best = side;
      }
    }
    side_of[i] = best;
  }
  std::vector<OrderRow> rows;
  for (int side = 0; side < 4; ++side) {
    const int c = side < 2 ? 1 : 0;  // the coordinate that is ordered
    std::vector<int> cls;
    for (int i = 0; i < m.n; ++i)
      if (side_of[i] == side) cls.push_back(i);
    std::stable_sort(cls.begin(), cls.end(),
                     [&](int a, int b) { return coord(m.start[a], c) < coord(m.start[b], c); });
    for (size_t t = 1; t < cls.size(); ++t) rows.push_back({cls[t - 1], cls[t], c});
  }
  return rows;
}

std::vector<OrderChain> order_chains(const Model& m) {
  std::vector<OrderChain> out;
  for (const OrderRow& o : m.order_rows) {
    if (out.empty() || out.back().robots.back() != o.lo || out.back().c != o.c)
      out.push_back({{o.lo}, o.c});
    out.back().robots.push_back(o.hi);
  }
  return out;
}

void canonical_order(const Model& m, std::vector<Vec2>* q) {
  // Each chain's targets sorted by its coordinate and handed out along the chain.
  for (const OrderChain& chain : order_chains(m)) {
    const int c = chain.c;
    std::vector<Vec2> pts;
    for (int i : chain.robots) pts.push_back((*q)[i]);
    std::stable_sort(pts.begin(), pts.end(),
                     [&](Vec2 a, Vec2 b) { return coord(a, c) < coord(b, c); });
    for (size_t k = 0; k < chain.robots.size(); ++k) (*q)[chain.robots[k]] = pts[k];
  }
}

}  // namespace formbench::milp::detail
