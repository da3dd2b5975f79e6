#include "awefarm/model/architecture.hpp"

#include <fmt/format.h>

#include "awefarm/core/enum_names.hpp"
#include "awefarm/core/error.hpp"

namespace awefarm::model {

namespace {
constexpr EnumNames<ArchitectureKind, 3> kArchitectureKind{{{ArchitectureKind::single, "single"},
                                                            {ArchitectureKind::dual, "dual"},
                                                            {ArchitectureKind::multi, "multi"}}};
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
int kite_count(ArchitectureKind kind, int kites) {
  if (kind == ArchitectureKind::multi) {
    if (kites < 1 || kites > kMaxKites)
      throw InputError("system.kites", std::to_string(kites),
                       fmt::format("must be an integer in [1, {}] with system.architecture = "
                                   "\"multi\"",
                                   kMaxKites));
    return kites;
  }
  const int n = kind == ArchitectureKind::dual ? 2 : 1;
  if (kites != 0 && kites != n)
    throw InputError("system.kites", std::to_string(kites),
                     fmt::format("must be {} with system.architecture = \"{}\" (or use \"multi\")",
                                 n, to_string(kind)));
  return n;
}

Architecture Architecture::multi(int kites) {
  const int n = kite_count(ArchitectureKind::multi, kites);
  if (n == 1) return single();
  std::vector<int> parent(n + 2, 1);
  parent[0] = -1;
  parent[1] = 0;
  return Architecture(std::move(parent));
}

Architecture Architecture::of(ArchitectureKind kind, int kites) {
  switch (kind) {
    case ArchitectureKind::multi:
      return multi(kites);
    case ArchitectureKind::dual:
      kite_count(kind, kites);
      return dual();
    case ArchitectureKind::single:
      break;
  }
  kite_count(kind, kites);
  return single();
}

std::string Architecture::name() const {
  if (num_nodes() == 2) return "S-AWES";
  bool star = num_nodes() >= 4 && num_kites() == num_nodes() - 2;  // every kite on node 1
  for (int k = 2; star && k < num_nodes(); ++k) star = parent_[k] == 1;
  if (!star) return "tree";
  return num_kites() == 2 ? "M-AWES" : fmt::format("M-AWES ({} kites)", num_kites());
}

}  // namespace awefarm::model
