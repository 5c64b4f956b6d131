#include "sim/components/carrier.hpp"

namespace icarus {

CarrierComponent::CarrierComponent(const Carrier& carrier) : Component("carrier"), carrier_(carrier) {
  if (carrier_.state_size() > 0) declare_state("aircraft (V chi gamma mu x y z)", carrier_.state_size());
}

// Handle pull: the case's initial flight condition (a release of a test article does
// not apply: a carrier is there only for the seats installed in it).
void CarrierComponent::release(const Release&, double* y) {
  if (has_state()) carrier_.initial_state(slice(y, 0));
}

// Equations (1)-(5) of sec. III.A (the aircraft's trajectory); the kinematics it gives
// are recomputed by each seat from the same state (Carrier::kinematics).
void CarrierComponent::derivatives(double t, const double* y, double* dy) {
  if (has_state()) carrier_.evaluate(t, slice(y, 0), slice(dy, 0));
}

}  // namespace icarus
