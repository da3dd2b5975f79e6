#pragma once
/// @file function.hpp
/// Recorder (records a scalar function on this thread's tape) and Function (the immutable,
/// thread-shareable result with value, sparse Jacobian and sparse Lagrangian Hessian).
/// Design, sweeps, colouring and the thread-safety contract: docs/ad.md.

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <span>
#include <vector>

#include "awefarm/ad/var.hpp"

namespace awefarm::ad {

namespace detail {
struct FunctionData;
}

/// A sparsity pattern as parallel (row, col) lists; entries are row-major ordered (sorted by
/// row, then column) and unique.
struct SparsityPattern {
  std::size_t n_rows = 0;
  std::size_t n_cols = 0;
  std::vector<std::uint32_t> rows;
  std::vector<std::uint32_t> cols;

  std::size_t nnz() const { return rows.size(); }
};

/// Caller-owned scratch memory for evaluating one Function (created by
/// Function::make_workspace()). One Workspace per thread; reusing it makes evaluation free of
/// heap allocation.
class Workspace {
 public:
  Workspace() = default;
  Workspace(Workspace&&) noexcept = default;
  Workspace& operator=(Workspace&&) noexcept = default;
  Workspace(const Workspace&) = delete;  // buffers are aligned in place: make a new one instead
  Workspace& operator=(const Workspace&) = delete;

 private:
  friend class Function;
  const detail::FunctionData* owner_ = nullptr;
  std::vector<double> values_;    // one per slot
  std::vector<double> partials_;  // two per operation: d result / d a, d result / d b
  std::vector<double> adjoints_;  // one per slot
  struct PlanBuffers {
    std::vector<double> tangents;          // slot-major, `stride` directions per slot
    std::vector<double> adjoint_tangents;  // slot-major, `stride` directions per slot
  };
  PlanBuffers plans_[3];  // Jacobian, Hessian, combined sweep (each keeps its zeros)
};

/// A recorded function F: R^n_in -> R^n_out. Immutable; copies share the recording, and all
/// evaluation methods are const and may be called concurrently from several threads, each
/// with its own Workspace.
class Function {
 public:
  /// An empty function (0 inputs, 0 outputs).
  Function();

  std::size_t n_in() const;
  std::size_t n_out() const;
  /// Number of operations on the tape after simplification (constant folding, dead-code and
  /// common-subexpression elimination).
  std::size_t n_ops() const;

  /// Scratch memory for this function.
  Workspace make_workspace() const;

  /// f = F(x).
  void eval(std::span<const double> x, std::span<double> f, Workspace& ws) const;

  /// Structural non-zeros of dF/dx (n_out x n_in), row-major.
  const SparsityPattern& jacobian_pattern() const;
  /// f = F(x) and the Jacobian values in jacobian_pattern() order.
  void eval_jacobian(std::span<const double> x, std::span<double> f, std::span<double> jac,
                     Workspace& ws) const;

  /// Structural non-zeros of the lower triangle (row >= col) of sum_i w_i d²F_i/dx² for any w,
  /// row-major (n_in x n_in).
  const SparsityPattern& hessian_pattern() const;
  /// The lower-triangle values of sum_i w_i d²F_i/dx² in hessian_pattern() order.
  void eval_hessian(std::span<const double> x, std::span<const double> w, std::span<double> hess,
                    Workspace& ws) const;
  /// F(x), its Jacobian and the Lagrangian Hessian in one forward and one reverse sweep.
  void eval_all(std::span<const double> x, std::span<const double> w, std::span<double> f,
                std::span<double> jac, std::span<double> hess, Workspace& ws) const;

  /// Number of seed directions (colours) of the compressed sweeps of eval_jacobian,
  /// eval_hessian and eval_all.
  std::size_t jacobian_colours() const;
  std::size_t hessian_colours() const;
  std::size_t combined_colours() const;

 private:
  friend class Recorder;
  explicit Function(std::shared_ptr<const detail::FunctionData> data);
  void check_workspace(const Workspace& ws) const;
  std::shared_ptr<const detail::FunctionData> data_;
};

/// Records a function on the calling thread. While a Recorder is alive its tape is the
/// thread's active tape (a nested Recorder shadows the outer one until it is destroyed; Vars
/// of the outer recording must not be used meanwhile). Declare all inputs first, compute the
/// outputs with Var arithmetic, then call finish().
/// @code
///   Recorder rec;
///   auto x = rec.independent(x0);
///   Function f = rec.finish({x[0] * x[1], sin(x[0])});
/// @endcode
class Recorder {
 public:
  Recorder();
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Declares n more inputs with value 0 (branches are then taken at 0: prefer independent()).
  std::vector<Var> inputs(std::size_t n);
  /// Declares x0.size() more inputs with the values x0 (the recording point).
  std::vector<Var> independent(std::span<const double> x0);
  /// Ends the recording: the outputs (constants allowed) define the Function. The tape is
  /// deactivated; Vars of this recording must not be used afterwards.
  Function finish(std::span<const Var> outputs);
  Function finish(std::initializer_list<Var> outputs) {
    return finish(std::span<const Var>(outputs.begin(), outputs.size()));
  }

 private:
  void deactivate();
  std::unique_ptr<detail::Tape> tape_;
  detail::Tape* previous_ = nullptr;
  bool active_ = false;
};

}  // namespace awefarm::ad
