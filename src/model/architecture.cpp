#include "awefarm/model/architecture.hpp"

#include <fmt/format.h>

#include "awefarm/core/enum_names.hpp"
#include "awefarm/core/error.hpp"

namespace awefarm::model {

namespace {
constexpr EnumNames<ArchitectureKind, 2> kArchitectureKind{
    {{ArchitectureKind::single, "single"}, {ArchitectureKind::dual, "dual"}}};
}  // namespace

std::string_view to_string(ArchitectureKind k) { return enum_name(kArchitectureKind, k); }
ArchitectureKind architecture_kind_from_string(std::string_view s, std::string_view field) {
  return enum_from_name(kArchitectureKind, s, field);
}

Architecture::Architecture(std::vector<int> parent) : parent_(std::move(parent)) {
  if (parent_.size() < 2)
    throw InputError("architecture.parent", fmt::format("{} nodes", parent_.size()),
                     "needs the ground and at least one node");
  if (parent_.size() > 10)
    throw InputError("architecture.parent", fmt::format("{} nodes", parent_.size()),
                     "at most 9 nodes above the ground (node labels are single digits)");
  parent_[0] = -1;
  const int n = num_nodes();
  children_.assign(n, {});
  for (int k = 1; k < n; ++k) {
    const int p = parent_[k];
    if (p < 0 || p >= k)
      throw InputError(fmt::format("architecture.parent[{}]", k), std::to_string(p),
                       "must be a node below it (0 <= parent < node)");
    if (p == 0 && k != 1)
      throw InputError(fmt::format("architecture.parent[{}]", k), "0",
                       "only node 1 may hang from the ground (one main tether)");
    children_[p].push_back(k);
  }
  is_kite_.assign(n, false);
  for (int k = 1; k < n; ++k)
    if (children_[k].empty()) {
      is_kite_[k] = true;
      kites_.push_back(k);
    }
}

Architecture Architecture::single() { return Architecture({-1, 0}); }
Architecture Architecture::dual() { return Architecture({-1, 0, 1, 1}); }
Architecture Architecture::of(ArchitectureKind kind) {
  return kind == ArchitectureKind::dual ? dual() : single();
}

std::string Architecture::name() const {
  if (num_nodes() == 2) return "S-AWES";
  if (num_nodes() == 4 && num_kites() == 2 && parent_[2] == 1 && parent_[3] == 1) return "M-AWES";
  return "tree";
}

}  // namespace awefarm::model
