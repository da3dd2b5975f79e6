#pragma once
// The farm layout figure (awefarm farm's farm.*, docs/figures.md).
#include "awefarm/plot/figure.hpp"
#include "awefarm/study/farm_study.hpp"

namespace awefarm::plot {

/// Top and side view of the farm like paper Fig. 1.
Figure farm_figure(const study::FarmStudyResult& r);

}  // namespace awefarm::plot
