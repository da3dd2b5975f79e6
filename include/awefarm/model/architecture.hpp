#pragma once
/// @file architecture.hpp
/// System architecture: a tree of nodes given by a parent map (docs/model-formulation.md §1.1).
/// Node 0 is the ground station; every node n ≥ 1 is the upper end of the straight tether segment
/// (n, parent(n)); kites are the leaves. The main tether is the segment (1, 0); all other
/// segments are secondary tethers with a common length l_s and diameter d_s.

#include <string>
#include <string_view>
#include <vector>

namespace awefarm::model {

/// The architectures a scenario names (`system.architecture`): the paper's two and N kites on
/// one main tether (docs/model-formulation.md §1.1).
enum class ArchitectureKind {
  single,  ///< S-AWES: one aircraft on the main tether
  dual,    ///< M-AWES: two aircraft on secondary tethers from one juncture node
  multi,   ///< N = `system.kites` aircraft (1..kMaxKites); N = 1, 2 are single and dual
};
/// "single" / "dual" / "multi".
std::string_view to_string(ArchitectureKind k);
/// @throws InputError(field, "\"s\"", "must be one of \"single\", \"dual\", \"multi\"").
ArchitectureKind architecture_kind_from_string(std::string_view s, std::string_view field);

/// Most kites of a "multi" unit (docs/model-formulation.md §1.1).
inline constexpr int kMaxKites = 6;
/// The number of kites of `kind`: 1 (single), 2 (dual) or `kites` (multi).
/// @throws InputError("system.kites", ...) if `kites` is not in [1, kMaxKites] for multi, or
/// is given (≠ 0) and differs from 1 / 2 for single / dual.
int kite_count(ArchitectureKind kind, int kites);

class Architecture {
 public:
  /// @param parent parent[n] for n = 1..N−1 (parent[0] is ignored); must form a tree rooted at
  ///        node 0 whose only child of the ground is node 1, with parent[n] < n.
  /// @throws InputError for an invalid tree.
  explicit Architecture(std::vector<int> parent);
  /// S-AWES {1:0}.
  static Architecture single();
  /// M-AWES {1:0, 2:1, 3:1}.
  static Architecture dual();
  /// N kites on secondary tethers from the juncture node 1: {1:0, 2:1, …, N+1:1}; N = 1 is
  /// single() (no juncture), N = 2 is dual(). @throws InputError unless 1 ≤ N ≤ kMaxKites.
  static Architecture multi(int kites);
  /// single(), dual() or multi(kite_count(kind, kites)).
  static Architecture of(ArchitectureKind kind, int kites = 0);

  int num_nodes() const { return static_cast<int>(parent_.size()); }  ///< including the ground
  int parent(int n) const { return parent_[n]; }
  bool is_kite(int n) const { return is_kite_[n]; }
  const std::vector<int>& kites() const { return kites_; }
  const std::vector<int>& children(int n) const { return children_[n]; }
  int num_kites() const { return static_cast<int>(kites_.size()); }
  bool has_secondary_tethers() const { return num_nodes() > 2; }
  /// awebox label "n p", e.g. "10", "21".
  std::string label(int n) const { return std::to_string(n) + std::to_string(parent_[n]); }
  /// label(n) for n = 1..N−1, the order of the nodes' position blocks q<label> in x.
  std::vector<std::string> node_labels() const {
    std::vector<std::string> out;
    for (int n = 1; n < num_nodes(); ++n) out.push_back(label(n));
    return out;
  }
  /// "S-AWES" / "M-AWES" / "M-AWES (N kites)" (N ≥ 3 kites on node 1) / "tree".
  std::string name() const;

 private:
  std::vector<int> parent_;
  std::vector<bool> is_kite_;
  std::vector<int> kites_;
  std::vector<std::vector<int>> children_;
};

}  // namespace awefarm::model
