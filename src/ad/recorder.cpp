#include <atomic>

#include "awefarm/ad/function.hpp"
#include "awefarm/core/error.hpp"
#include "function_data.hpp"

namespace awefarm::ad {

namespace detail {
void throw_foreign_var() {
  throw InternalError(
      "awefarm::ad: a Var was used outside the recording that created it (no active Recorder "
      "on this thread, a nested Recorder is active, or the recording has finished)");
}
}  // namespace detail

namespace {
std::uint32_t next_tag() {
  static std::atomic<std::uint32_t> counter{0};
  std::uint32_t t;
  do {
    t = counter.fetch_add(1, std::memory_order_relaxed) + 1;
  } while (t == 0);
  return t;
}
}  // namespace

Recorder::Recorder() : tape_(std::make_unique<detail::Tape>()) {
  tape_->tag = next_tag();
  tape_->ops.reserve(1024);
  previous_ = detail::active_tape;
  detail::active_tape = tape_.get();
  active_ = true;
}

Recorder::~Recorder() {
  if (active_) detail::active_tape = previous_;
}

void Recorder::deactivate() {
  AWEFARM_DEMAND(active_ && detail::active_tape == tape_.get());
  detail::active_tape = previous_;
  active_ = false;
}

std::vector<Var> Recorder::inputs(std::size_t n) {
  const std::vector<double> zeros(n, 0.0);
  return independent(zeros);
}

std::vector<Var> Recorder::independent(std::span<const double> x0) {
  if (!active_) throw InternalError("awefarm::ad::Recorder::independent: recording has finished");
  if (!tape_->ops.empty())
    throw InternalError(
        "awefarm::ad::Recorder::independent: declare all inputs before recording operations");
  std::vector<Var> vars;
  vars.reserve(x0.size());
  for (double v : x0) vars.push_back(detail::VarAccess::make(v, tape_->n_in++, tape_->tag));
  return vars;
}

Function Recorder::finish(std::span<const Var> outputs) {
  if (!active_) throw InternalError("awefarm::ad::Recorder::finish: called twice");
  std::vector<std::uint32_t> slots;
  slots.reserve(outputs.size());
  for (const Var& y : outputs) {
    if (y.is_constant()) {
      slots.push_back(tape_->push(detail::OpCode::kConst, 0, 0, y.value()));
    } else {
      if (detail::VarAccess::tag(y) != tape_->tag) detail::throw_foreign_var();
      slots.push_back(detail::VarAccess::slot(y));
    }
  }
  deactivate();
  auto data = std::make_shared<detail::FunctionData>(detail::build_function(*tape_, slots));
  tape_.reset();
  return Function(std::move(data));
}

}  // namespace awefarm::ad
