#include "sim/trajectory.hpp"

namespace icarus {

int Trajectory::column(const std::string& name) const {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i].name == name) return static_cast<int>(i);
  return -1;
}

std::optional<double> Trajectory::event_time(const std::string& name) const {
  for (const auto& e : events)
    if (e.name == name) return e.t_s;
  return std::nullopt;
}

void PeakSet::update(double t, const Vec3& a) {
  if (!seen) {
    for (int i = 0; i < 3; ++i) max[i] = min[i] = {a[i], t};
    magnitude = {a.norm(), t};
    seen = true;
    return;
  }
  for (int i = 0; i < 3; ++i) {
    if (a[i] > max[i].value) max[i] = {a[i], t};
    if (a[i] < min[i].value) min[i] = {a[i], t};
  }
  if (a.norm() > magnitude.value) magnitude = {a.norm(), t};
}

}  // namespace icarus
