#pragma once
// The state events (witnesses) of the seat system, declared by the units that own them
// (sim/seat/*: each unit's declare_witnesses()), as the assembly's components declare
// theirs: a unit declares each of its witnesses once, with its name, crossing
// direction and whether the integrator logs it, and keeps the id it is given; it
// writes their guard values and says which are active. Numbering: the phase
// boundaries in the order the units declare them. (The tension-only lines going taut
// or slack are the line owners' components' witnesses: sim/components/.)
#include <string>
#include <vector>

#include "sim/core/hybrid.hpp"

namespace icarus {

class SeatWitnessTable {
 public:
  // A phase boundary; logged under its name unless the unit's reaction logs it itself
  // (a state reached another way too). `id` receives its number at finish().
  void event(int* id, std::string name, Crossing direction, bool logged = true) {
    events_.push_back({id, Witness{std::move(name), direction, logged}});
  }
  // Numbers every declared witness and writes each unit's id.
  void finish() {
    all_.clear();
    for (auto& d : events_) {
      *d.id = static_cast<int>(all_.size());
      all_.push_back(d.witness);
    }
  }
  const std::vector<Witness>& witnesses() const { return all_; }
  int size() const { return static_cast<int>(all_.size()); }

 private:
  struct Declared {
    int* id;
    Witness witness;
  };
  std::vector<Declared> events_;
  std::vector<Witness> all_;
};

}  // namespace icarus
