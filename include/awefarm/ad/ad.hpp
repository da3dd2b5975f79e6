#pragma once
/// @file ad.hpp
/// The automatic-differentiation layer in one include: Var, Recorder, Function, Eigen support
/// and the derivative checker. See docs/ad.md.

#include "awefarm/ad/derivative_check.hpp"
#include "awefarm/ad/eigen.hpp"
#include "awefarm/ad/function.hpp"
#include "awefarm/ad/var.hpp"
