#include "physics/reference/step_profile.hpp"

namespace trayseg {

StepProfile& StepProfile::operator+=(const StepProfile& o) {
  first_half += o.first_half;
  inner_forces += o.inner_forces;
  wait += o.wait;
  wait_steps.merge(o.wait_steps);
  rebuild += o.rebuild;
  outer_forces += o.outer_forces;
  impulses += o.impulses;
  final_kick += o.final_kick;
  sweeps += o.sweeps;
  return *this;
}

std::vector<Backend::PhaseTime> phase_times(const StepProfile& sum, int threads, std::uint64_t steps) {
  if (steps == 0) return {};
  const double per = 1.0 / (double(steps) * double(threads));
  // The block's last kick is a kick too; the forces include adding their impulses.
  const double kick = double(sum.first_half + sum.final_kick) * per;
  const double forces = double(sum.inner_forces + sum.outer_forces + sum.impulses) * per;
  std::vector<Backend::PhaseTime> p = {{"kick, drift, drag and noise", kick}, {"contact forces", forces}};
  // Sweeps do both in one pass (the steps above are those outside sweeps).
  if (sum.sweeps > 0) p.push_back({"sweeps: kicks, drifts, noise and forces together", double(sum.sweeps) * per});
  const TickHistogram& w = sum.wait_steps;
  if (threads > 1)
    p.push_back({"waiting at the step barrier", double(sum.wait) * per, w.quantile(0.5), w.quantile(0.9),
                 w.quantile(0.99)});
  p.push_back({"neighbour-list rebuilds (one thread)", double(sum.rebuild) / double(steps)});
  return p;
}

}  // namespace trayseg
