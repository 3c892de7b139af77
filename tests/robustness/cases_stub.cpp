#include "robustness/robustness.hpp"
namespace volray::robustness {
std::vector<Case> boundedWorkCases() {
  return {};
}
std::vector<Case> memorySafetyCases() {
  return {};
}
std::vector<Case> messageCases() {
  return {};
}
}  // namespace volray::robustness
