#include "awefarm/model/variables.hpp"

#include <fmt/format.h>

#include "awefarm/core/error.hpp"

namespace awefarm::model {

int VariableSet::add(std::string name, int size, std::string unit, double scale, double lb,
                     double ub) {
  AWEFARM_DEMAND(!contains(name) && size > 0 && scale > 0);
  VarBlock b;
  b.name = std::move(name);
  b.offset = size_;
  b.size = size;
  b.unit = std::move(unit);
  b.scale = scale;
  b.lb.assign(size, lb);
  b.ub.assign(size, ub);
  blocks_.push_back(std::move(b));
  size_ += size;
  return blocks_.back().offset;
}

bool VariableSet::contains(const std::string& name) const {
  for (const auto& b : blocks_)
    if (b.name == name) return true;
  return false;
}

const VarBlock& VariableSet::block(const std::string& name) const {
  for (const auto& b : blocks_)
    if (b.name == name) return b;
  throw InternalError("no variable " + cls_ + "." + name);
}
VarBlock& VariableSet::block(const std::string& name) {
  for (auto& b : blocks_)
    if (b.name == name) return b;
  throw InternalError("no variable " + cls_ + "." + name);
}

std::string VariableSet::component_name(int i) const {
  for (const auto& b : blocks_)
    if (i >= b.offset && i < b.offset + b.size)
      return b.size == 1 ? b.name : fmt::format("{}[{}]", b.name, i - b.offset);
  throw InternalError(fmt::format("{} index {} out of range", cls_, i));
}

std::vector<double> VariableSet::scales() const {
  std::vector<double> s;
  for (const auto& b : blocks_) s.insert(s.end(), b.size, b.scale);
  return s;
}
std::vector<double> VariableSet::lower() const {
  std::vector<double> s;
  for (const auto& b : blocks_) s.insert(s.end(), b.lb.begin(), b.lb.end());
  return s;
}
std::vector<double> VariableSet::upper() const {
  std::vector<double> s;
  for (const auto& b : blocks_) s.insert(s.end(), b.ub.begin(), b.ub.end());
  return s;
}

}  // namespace awefarm::model
