#include "towsim/model/model.hpp"

#include <numeric>

namespace towsim {

double Cable::scope() const { return std::accumulate(link_length.begin(), link_length.end(), 0.0); }

}  // namespace towsim
