#pragma once
// The cross-section the synthetic drifts of these tests share: 4 m wide, walls 3.5 m high,
// an arched roof 0.5 m higher in the middle.

namespace adit::test {

/// Calls add(u, z) for each surface point of one slice of the drift (u across it, left
/// positive; z up from the floor), `step` apart: floor, roof, left wall, right wall in turn.
template <typename Add>
void drift_cross_section(Add&& add, double step = 0.1) {
  for (double u = -2.0; u <= 2.0; u += step) {
    add(u, 0.0);
    add(u, 3.5 + 0.5 * (1 - u * u / 4));
    add(2.0, 1.75 + u * 0.875);
    add(-2.0, 1.75 + u * 0.875);
  }
}

}  // namespace adit::test
