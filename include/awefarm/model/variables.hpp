#pragma once
/// @file variables.hpp
/// Named variable layout of a system (docs/model-formulation.md §1.2–1.3, awebox names and order):
/// states x, their derivatives ẋ, controls u, algebraic variables z, free parameters θ and fixed
/// (homotopy) parameters p. Every block has a unit, a default scale and bounds.

#include <limits>
#include <string>
#include <vector>

namespace awefarm::model {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct VarBlock {
  std::string name;  ///< awebox name, e.g. "q21", "lambda10", "l_t"
  int offset = 0;    ///< index of the first component within its set
  int size = 1;
  std::string unit;            ///< e.g. "m", "m/s", "rad", "N/m", "-"
  double scale = 1;            ///< default scale (v_SI = scale · v_scaled)
  std::vector<double> lb, ub;  ///< default bounds per component (±inf: none)
};

/// An ordered list of blocks forming one variable class.
class VariableSet {
 public:
  explicit VariableSet(std::string cls) : cls_(std::move(cls)) {}
  /// Appends a block; returns its offset.
  int add(std::string name, int size, std::string unit, double scale, double lb = -kInf,
          double ub = kInf);
  int size() const { return size_; }
  const std::vector<VarBlock>& blocks() const { return blocks_; }
  bool contains(const std::string& name) const;
  /// @throws InternalError for an unknown name.
  const VarBlock& block(const std::string& name) const;
  VarBlock& block(const std::string& name);
  int offset(const std::string& name) const { return block(name).offset; }
  /// "q21[2]" style name of component i.
  std::string component_name(int i) const;
  /// Per-component scales, lower and upper bounds.
  std::vector<double> scales() const;
  std::vector<double> lower() const;
  std::vector<double> upper() const;
  const std::string& cls() const { return cls_; }

 private:
  std::string cls_;
  std::vector<VarBlock> blocks_;
  int size_ = 0;
};

struct VariableLayout {
  VariableSet x{"x"}, xdot{"xdot"}, u{"u"}, z{"z"}, theta{"theta"}, p{"p"};
  /// Offsets of the sets in the concatenated point vector [ẋ, x, u, z, θ, p].
  int off_xdot() const { return 0; }
  int off_x() const { return xdot.size(); }
  int off_u() const { return off_x() + x.size(); }
  int off_z() const { return off_u() + u.size(); }
  int off_theta() const { return off_z() + z.size(); }
  int off_p() const { return off_theta() + theta.size(); }
  int point_size() const { return off_p() + p.size(); }
};

}  // namespace awefarm::model
