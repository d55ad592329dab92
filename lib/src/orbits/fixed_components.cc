#include "swc/orbits/fixed_components.h"

#include <cstddef>

#include "swc/core/validate.h"

namespace swc::orbits {

std::string fixed_components_reason(const std::vector<int>& fixed, int dim,
                                    const std::string& count_note) {
  const auto bad = [](const std::string& name, double v, const std::string& expected) {
    return name + " = " + format_double(v) + " is invalid: expected " + expected;
  };
  std::vector<bool> seen(static_cast<std::size_t>(dim), false);
  for (std::size_t j = 0; j < fixed.size(); ++j) {
    const std::string name = "fixed[" + std::to_string(j) + "]";
    if (fixed[j] < 0 || fixed[j] >= dim)
      return bad(name, fixed[j], "a state index 0 <= i < N = " + std::to_string(dim));
    if (seen[static_cast<std::size_t>(fixed[j])]) return bad(name, fixed[j], "distinct indices");
    seen[static_cast<std::size_t>(fixed[j])] = true;
  }
  if (static_cast<int>(fixed.size()) >= dim)
    return bad("fixed.size()", static_cast<double>(fixed.size()),
               "fewer than N = " + std::to_string(dim) + " fixed components" + count_note);
  return {};
}

}  // namespace swc::orbits
