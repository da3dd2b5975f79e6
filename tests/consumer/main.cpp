// Uses the installed awefarm library as a downstream project would: reads a scenario text with
// an override, checks it, and prints the resolved problem's grid and the paper's case B radius.
#include <cstdio>
#include <string>

#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/study/paper_cases.hpp"

int main() {
  const auto problem =
      awefarm::io::read_orbit_scenario("[system]\narchitecture = \"single\"\n", "consumer", {},
                                       awefarm::io::parse_overrides({"ocp.n_intervals=12"}));
  const awefarm::study::ValidatedProblem checked(problem);
  std::printf("intervals %d, case B R %.1f m\n", checked.get().ocp.n_intervals,
              awefarm::study::paper_row('B').radius);
  return checked.get().ocp.n_intervals == 12 ? 0 : 1;
}
