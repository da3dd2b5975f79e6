#pragma once
// Graph colourings for compressed derivative evaluation (src/ad only).

#include <cstdint>
#include <vector>

namespace awefarm::ad::detail {

/// Undirected graph as adjacency lists (no self loops, no duplicates).
using Graph = std::vector<std::vector<std::uint32_t>>;

/// Vertex orderings tried by the colourings: natural, largest-degree-first, smallest-last, and
/// `n_random` seeded shuffles.
std::vector<std::vector<std::uint32_t>> candidate_orders(const Graph& g, int n_random);

/// Greedy distance-1 colouring in the given order; colours are 0..k-1.
std::vector<std::uint32_t> greedy_colouring(const Graph& g,
                                            const std::vector<std::uint32_t>& order);

/// Greedy star colouring (Gebremedhin, Manne, Pothen 2005, Alg. 4.1): a distance-1 colouring in
/// which every path on four vertices uses at least three colours.
std::vector<std::uint32_t> star_colouring(const Graph& g, const std::vector<std::uint32_t>& order);

/// Greedy distance-2 colouring (always a star colouring; the fallback).
std::vector<std::uint32_t> distance2_colouring(const Graph& g,
                                               const std::vector<std::uint32_t>& order);

}  // namespace awefarm::ad::detail
