#include "colouring.hpp"

#include <algorithm>
#include <numeric>
#include <random>

namespace awefarm::ad::detail {

namespace {
constexpr std::uint32_t kNone = ~std::uint32_t{0};

std::uint32_t smallest_allowed(std::vector<std::uint32_t>& mark, std::uint32_t stamp) {
  std::uint32_t c = 0;
  while (c < mark.size() && mark[c] == stamp) ++c;
  return c;
}

void forbid(std::vector<std::uint32_t>& mark, std::uint32_t colour, std::uint32_t stamp) {
  if (colour >= mark.size()) mark.resize(colour + 1, kNone);
  mark[colour] = stamp;
}
}  // namespace

std::vector<std::vector<std::uint32_t>> candidate_orders(const Graph& g, int n_random) {
  const auto n = static_cast<std::uint32_t>(g.size());
  std::vector<std::vector<std::uint32_t>> orders;
  std::vector<std::uint32_t> natural(n);
  std::iota(natural.begin(), natural.end(), 0u);
  orders.push_back(natural);

  std::vector<std::uint32_t> largest = natural;
  std::stable_sort(largest.begin(), largest.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return g[a].size() > g[b].size(); });
  orders.push_back(largest);

  // Smallest-last: repeatedly remove a vertex of minimum remaining degree; colour in reverse.
  std::vector<std::uint32_t> degree(n);
  for (std::uint32_t v = 0; v < n; ++v) degree[v] = static_cast<std::uint32_t>(g[v].size());
  std::vector<bool> removed(n, false);
  std::vector<std::uint32_t> smallest_last;
  for (std::uint32_t step = 0; step < n; ++step) {
    std::uint32_t best = kNone;
    for (std::uint32_t v = 0; v < n; ++v)
      if (!removed[v] && (best == kNone || degree[v] < degree[best])) best = v;
    removed[best] = true;
    smallest_last.push_back(best);
    for (std::uint32_t w : g[best])
      if (!removed[w]) --degree[w];
  }
  std::reverse(smallest_last.begin(), smallest_last.end());
  orders.push_back(smallest_last);

  std::mt19937 rng(12345u);
  for (int r = 0; r < n_random; ++r) {
    std::vector<std::uint32_t> o = largest;
    std::shuffle(o.begin(), o.end(), rng);
    orders.push_back(std::move(o));
  }
  return orders;
}

std::vector<std::uint32_t> greedy_colouring(const Graph& g,
                                            const std::vector<std::uint32_t>& order) {
  std::vector<std::uint32_t> colour(g.size(), kNone);
  std::vector<std::uint32_t> mark;
  std::uint32_t stamp = 0;
  for (std::uint32_t v : order) {
    ++stamp;
    for (std::uint32_t w : g[v])
      if (colour[w] != kNone) forbid(mark, colour[w], stamp);
    colour[v] = smallest_allowed(mark, stamp);
  }
  return colour;
}

std::vector<std::uint32_t> star_colouring(const Graph& g, const std::vector<std::uint32_t>& order) {
  std::vector<std::uint32_t> colour(g.size(), kNone);
  std::vector<std::uint32_t> mark;
  std::uint32_t stamp = 0;
  for (std::uint32_t v : order) {
    ++stamp;
    for (std::uint32_t w : g[v]) {
      if (colour[w] != kNone) forbid(mark, colour[w], stamp);
      for (std::uint32_t x : g[w]) {
        if (x == v || colour[x] == kNone) continue;
        if (colour[w] == kNone) {
          forbid(mark, colour[x], stamp);
        } else {
          for (std::uint32_t y : g[x]) {
            if (y != w && colour[y] != kNone && colour[y] == colour[w]) {
              forbid(mark, colour[x], stamp);
              break;
            }
          }
        }
      }
    }
    colour[v] = smallest_allowed(mark, stamp);
  }
  return colour;
}

std::vector<std::uint32_t> distance2_colouring(const Graph& g,
                                               const std::vector<std::uint32_t>& order) {
  std::vector<std::uint32_t> colour(g.size(), kNone);
  std::vector<std::uint32_t> mark;
  std::uint32_t stamp = 0;
  for (std::uint32_t v : order) {
    ++stamp;
    for (std::uint32_t w : g[v]) {
      if (colour[w] != kNone) forbid(mark, colour[w], stamp);
      for (std::uint32_t x : g[w])
        if (x != v && colour[x] != kNone) forbid(mark, colour[x], stamp);
    }
    colour[v] = smallest_allowed(mark, stamp);
  }
  return colour;
}

}  // namespace awefarm::ad::detail
