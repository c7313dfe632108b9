#pragma once
// Internal to solvers/: the IDA solve of ida_integrator.cpp with hooks for an extension that
// needs the IDA memory (the forward sensitivities of ida_sensitivity.cpp). Raw SUNDIALS
// handles: only solvers/*.cpp include this header.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "solvers/integrator.hpp"

namespace railflex::solvers::ida_detail {

class StepperHooks {
 public:
  virtual ~StepperHooks() = default;
  // After IDAInit, the tolerances and the linear solver, before the first step (e.g.
  // IDASensInit). IDA's user data is the stepper's; hooks_of() finds these hooks from it.
  virtual void init(void* mem, SUNContext ctx) = 0;
  // After each consistent-initial-condition computation (IDACalcIC) at t.
  virtual void after_initial_condition(void* mem, double t) = 0;
  // The state at t (an output time inside the last step, or the step's end) was just read.
  virtual void at(void* mem, double t) = 0;
  // An event re-initialises the solve at t.
  virtual void reinitialise(void* mem, double t) = 0;
};

// IdaIntegrator::solve with hooks (may be null).
SolveResult solve_ida(model::DaeSystem& system, const SolveRequest& request,
                      const IntegratorOptions& options, StepperHooks* hooks);

// The hooks of the solve whose IDA user data is `user_data` (for C callbacks).
StepperHooks* hooks_of(void* user_data);

}  // namespace railflex::solvers::ida_detail
